// A uniform fixed bed through the whole coupled pipeline (void fraction ->
// footprint-sampled Di Felice drag -> exchange deposition -> steady fluid
// solve, Picard on the drag): the permeability must equal the closed form of
// our formulation, K = mu n^2 / (N c(|u|)), u = U/n the interstitial velocity
// (docs/coupling.md), within 1 % on two grids. Spheres sit on a lattice
// commensurate with the cells (one per cell, or 8 of half the size), so n and beta are uniform;
// the sphere size follows the cell so both grids have the same porosity.
#include "CoupleTest.h"
#include "couple/DiFelice.h"
#include "couple/Exchange.h"
#include "couple/FluidForces.h"
#include "couple/Interpolation.h"
#include "couple/VoidFraction.h"
#include "fvm/FlowDiagnostics.h"
#include "fvm/FlowSolver.h"
#include <cmath>
#include <memory>

using namespace testing_couple;

namespace {
const double kPi = 3.14159265358979323846;

struct Result {
  double K, Kclosed, n;
  int picard;
};

// nx cells along the flow; `sub` spheres per cell edge (sub^3 per cell).
Result run(int nx, int sub) {
  const double L = 4e-3, W = 1e-3, U = 0.01, mu = 1e-3, rho = 1000, d = 60e-6 * 32.0 / nx;
  mesh::GridSpec g;
  g.cells = {nx, nx / 4, nx / 4};
  g.length = {L, W, W};
  g.sideY = g.sideZ = mesh::SideKind::Periodic;
  mesh::Grid grid(PETSC_COMM_WORLD, g, 4);
  fvm::Medium medium(grid);
  fvm::FlowBoundary bc;
  bc.inletSuperficial = [U](double, double) { return U; };
  fvm::SolverSettings s;
  s.linearRtol = 1e-11;
  s.picardRtol = 1e-10;
  fvm::FlowSolver solver(grid, {rho, mu, true}, bc, s);
  // Owned spheres on the sub-lattice of the owned cells.
  std::vector<double> x, r;
  auto o = grid.ownedStart(), c = grid.ownedCount();
  for (PetscInt k = o[2]; k < o[2] + c[2]; ++k)
    for (PetscInt j = o[1]; j < o[1] + c[1]; ++j)
      for (PetscInt i = o[0]; i < o[0] + c[0]; ++i)
        for (int a = 0; a < sub; ++a)
          for (int b = 0; b < sub; ++b)
            for (int e = 0; e < sub; ++e) {
              x.push_back((i + (a + 0.5) / sub) * grid.h(0));
              x.push_back((j + (b + 0.5) / sub) * grid.h(1));
              x.push_back((k + (e + 0.5) / sub) * grid.h(2));
              r.push_back(0.5 * d / sub);
            }
  // The sphere diameter scales with the cell, so both grids have the same porosity.
  couple::VoidFraction vf(grid, {couple::VoidFractionMethod::Exact, 0.05});
  vf.compute(x.data(), r.data(), (int)r.size(), medium);
  couple::Interpolation ip(grid, mu);
  couple::ExchangeDeposition ex(grid);
  couple::FluidForceParams fp;
  fp.density = rho;
  fp.viscosity = mu;
  couple::FluidForces ff(fp);
  fvm::CellFields cells(grid);
  const int n = (int)r.size();
  std::vector<double> up(3 * n, 0.0), uf(3 * n, 0.0), nf(n, 1.0);
  couple::ParticleForces pf;
  solver.setMediumUpdate([&](Vec state, fvm::Medium &m) {
    cells.fill(solver.assembler(), grid, m, state);
    ip.update(cells.velocity, cells.pressure, &m);
    ip.sampleFootprint(vf.footprints(), uf.data(), nf.data());
    ff.compute(n, r.data(), up.data(), uf.data(), nf.data(), nullptr, nullptr, pf);
    ex.deposit(vf.footprints(), pf.coefficient.data(), up.data(), nullptr, m);
  });
  auto rep = solver.solveSteady(medium);
  if (!rep.converged) say("solve failed: %s\n", rep.reason.c_str());
  auto pm = fvm::planeMeanPressure(grid, solver.state());
  const double dp = fvm::inletPressure(pm); // the bed fills the box; p = 0 at the outlet
  double nmin, nmax;
  medium.porosityRange(nmin, nmax);
  const double cellVolume = grid.cellVolume();
  const double Nv = sub * sub * sub / cellVolume;
  const double nb = nmin, ds = d / sub;
  const double cc = couple::DiFelice::coefficient(ds, nb, U / nb, rho, mu);
  Result res{U * mu * L / dp, mu * nb * nb / (Nv * cc), nb, rep.picardIterations};
  say("nx=%d, %d^3 spheres per cell: n = %.6f (spread %.1e), K = %.6e, closed form %.6e (%+.2e), picard %d\n", nx, sub,
      nb, nmax - nmin, res.K, res.Kclosed, res.K / res.Kclosed - 1, res.picard);
  return res;
}
} // namespace

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  Checker ck;
  {
    Result a = run(32, 1), b = run(64, 1), c = run(64, 2);
    ck.below("grid 32: |K / K_closed - 1|", std::fabs(a.K / a.Kclosed - 1), 0.01);
    ck.below("grid 64, 1 sphere per cell: |K / K_closed - 1|", std::fabs(b.K / b.Kclosed - 1), 0.01);
    ck.below("grid 64, 8 spheres per cell: |K / K_closed - 1|", std::fabs(c.K / c.Kclosed - 1), 0.01);
    ck.below("porosity equal on both grids", std::fabs(a.n - b.n), 1e-12);
  }
  int rc = ck.finish();
  PetscFinalize();
  return rc;
}
