// Uses the installed fibreperm libraries from outside the tree and checks the results
// against closed forms: a fibre's sphere chain (dem), the Di Felice closure from the
// closure registry in its Stokes limit (couple), and a fluid grid on a PETSc DMDA
// (mesh). Prints one line per check; exit 0 only if all pass. Run as mpirun -n 1.
#include "couple/closures/DragClosure.h"
#include "dem/FibreBuilder.h"
#include "mesh/Grid.h"
#include <petscsys.h>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

namespace {

int failures = 0;

void check(const char *what, double got, double want, double relTol = 1e-12) {
  const bool ok = std::fabs(got - want) <= relTol * std::fabs(want);
  std::printf("%s %s: %.15g (expected %.15g)\n", ok ? "ok  " : "FAIL", what, got, want);
  if (!ok) ++failures;
}

void checkTrue(const char *what, bool ok) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what);
  if (!ok) ++failures;
}

void run() {
  const double pi = 3.14159265358979323846;

  // dem: the default fibre, d = 80 um, L = 3.2 mm, touching spheres: the centres span
  // L - d = 39 d, so 39 bonds of exactly d and 40 spheres, whose segments sum to L.
  dem::FibreSpec f;
  check("dem::spheresPerFibre", dem::spheresPerFibre(f), 40);
  check("dem::chainSpacing", dem::chainSpacing(f), f.diameter);
  double length = 0, volume = 0;
  for (int k = 0; k < 40; ++k) {
    length += dem::segmentLength(f, k);
    volume += dem::segmentVolume(f, k);
  }
  check("dem::segmentLength sum", length, f.length);
  check("dem::segmentVolume sum", volume, 0.25 * pi * f.diameter * f.diameter * f.length);

  // couple: the registry (generated DragClosureStyles.h) holds both closures; Di Felice
  // at zero slip is the Stokes limit c = 1/8 * 23.04 pi mu n^-2.7 per metre, isotropic,
  // and the uniform bed's permeability is then K = n^4.7 d^2 / (11.52 (1 - n)).
  const std::string names = couple::dragClosureNames();
  checkTrue(("registry lists difelice and fibre_array: " + names).c_str(),
            names.find("difelice") != std::string::npos && names.find("fibre_array") != std::string::npos);
  bool refused = false;
  try {
    couple::makeDragClosure("no_such_closure", {});
  } catch (const std::invalid_argument &) {
    refused = true;
  }
  checkTrue("registry refuses an unknown closure", refused);
  couple::DragClosureParams p; // d = 80 um, rho = 1000 kg/m^3, mu = 1e-3 Pa s
  const auto closure = couple::makeDragClosure("difelice", p);
  for (double n : {0.5, 0.65, 0.8}) {
    const couple::DragCoefficients c = closure->perLength(n, 0.0, 0.0);
    const double stokes = 2.88 * pi * p.viscosity * std::pow(n, -2.7);
    check("difelice transverse, Stokes limit", c.transverse, stokes);
    check("difelice axial, Stokes limit", c.axial, stokes);
    check("uniformBedPermeability, Stokes limit", couple::uniformBedPermeability(*closure, p, n, 0.0),
          std::pow(n, 4.7) * p.diameter * p.diameter / (11.52 * (1 - n)));
  }

  // mesh: an 8 x 4 x 2 grid on [0,2]x[0,1]x[0,0.5], periodic in y, dof 4: h = 0.25
  // everywhere, and the ranks own all 64 cells between them.
  mesh::GridSpec spec;
  spec.length = {2, 1, 0.5};
  spec.cells = {8, 4, 2};
  spec.sideY = mesh::SideKind::Periodic;
  mesh::Grid grid(PETSC_COMM_WORLD, spec, 4);
  for (int d = 0; d < 3; ++d) check("mesh::Grid::h", grid.h(d), 0.25);
  check("mesh::Grid::cellVolume", grid.cellVolume(), 0.015625);
  checkTrue("mesh::Grid periodic in y only", !grid.periodic(0) && grid.periodic(1) && !grid.periodic(2));
  const mesh::Int3 owned = grid.ownedCount();
  long cells = (long)owned[0] * owned[1] * owned[2], total = 0;
  MPI_Allreduce(&cells, &total, 1, MPI_LONG, MPI_SUM, PETSC_COMM_WORLD);
  check("mesh::Grid owned cells, all ranks", (double)total, 64);
  PetscInt dof = 0;
  DMDAGetInfo(grid.dm(), nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, &dof, nullptr, nullptr,
              nullptr, nullptr, nullptr);
  check("DMDA dof", (double)dof, 4);
}

} // namespace

int main(int argc, char **argv) {
  if (PetscInitialize(&argc, &argv, nullptr, nullptr)) {
    std::fprintf(stderr, "fibreperm_outside: PetscInitialize failed\n");
    return 2;
  }
  try {
    run();
  } catch (const std::exception &e) {
    std::printf("FAIL exception: %s\n", e.what());
    ++failures;
  }
  std::printf("%s: %d check(s) failed\n", failures ? "FAILED" : "PASSED", failures);
  PetscFinalize();
  return failures ? 1 : 0;
}
