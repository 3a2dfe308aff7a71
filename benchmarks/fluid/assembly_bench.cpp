// Assembly throughput of the staggered flow operator on bench C's grid
// (../shared/bench/README.md case C: 100 x 40 x 40 cells, 5 x 2 x 2 mm, slip sides,
// uniform Darcy resistance, convection on): the first assembly (pattern, slots and
// matrix creation) once, then -repeat Picard re-assemblies (Variable part only) and
// -repeat full re-assemblies (medium changed). Prints the best and median time of
// each and rows per second: the best is the figure least disturbed by this VM's
// run-to-run drift. Not a test.
//   mpirun -n 1 build/benchmarks/fluid/assembly_bench [-repeat 10] [-cells 100,40,40]
#include "fvm/StaggeredAssembler.h"
#include "fvm/Medium.h"
#include "sys/LargePages.h"
#include <algorithm>
#include <cstdio>
#include <vector>

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
} // namespace

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, "assembly_bench: assembly throughput on bench C's grid\n");
  sys::useLargePagesForPetsc(); // as fibreperm does
  sys::useLargePagesForHeap(PETSC_COMM_WORLD);
  {
    PetscInt repeat = 10, cells[3] = {100, 40, 40}, three = 3;
    PetscOptionsGetInt(nullptr, nullptr, "-repeat", &repeat, nullptr);
    PetscOptionsGetIntArray(nullptr, nullptr, "-cells", cells, &three, nullptr);
    mesh::GridSpec spec;
    spec.cells = {cells[0], cells[1], cells[2]};
    spec.length = {5e-5 * cells[0], 5e-5 * cells[1], 5e-5 * cells[2]};
    spec.sideY = spec.sideZ = mesh::SideKind::Slip;
    mesh::Grid grid(PETSC_COMM_WORLD, spec, 4);
    fvm::Medium medium(grid);
    medium.setClearFluid();
    const double mu = 1e-3, K = 1.12e-10, U = 0.01;
    medium.forEachCell([&](double, double, double, PetscScalar *v) { v[fvm::kBeta] = mu / K; });
    fvm::FluidProperties fluid; // water, convection on (hybrid)
    fvm::FlowBoundary bc;
    bc.inletSuperficial = [U](double, double) { return U; };
    PetscBool kernel = PETSC_TRUE;
    PetscOptionsGetBool(nullptr, nullptr, "-interior_kernel", &kernel, nullptr);
    fvm::StaggeredAssembler asmb(grid, fluid, bc, kernel);
    Vec medLocal = medium.ghosted(), state, stateLocal, b;
    DMCreateGlobalVector(grid.dm(), &state);
    DMCreateLocalVector(grid.dm(), &stateLocal);
    VecDuplicate(state, &b);
    VecStrideSet(state, 0, U); // plug flow: what a steady solve from rest linearises about
    DMGlobalToLocal(grid.dm(), state, INSERT_VALUES, stateLocal);
    fvm::AssemblyState st{medLocal, stateLocal, nullptr, 0.0};
    Mat A = nullptr;
    PetscInt rows;
    VecGetSize(b, &rows);
    // Wall time from a common start to the last rank's finish (an assembly ends in the
    // collective MatAssemblyEnd, so a rank's own time would include its wait).
    auto timed = [&](bool refresh) {
      MPI_Barrier(PETSC_COMM_WORLD);
      const double t0 = MPI_Wtime();
      asmb.assemble(A, b, st, refresh);
      MPI_Barrier(PETSC_COMM_WORLD);
      return MPI_Wtime() - t0;
    };
    const double first = timed(true);
    std::vector<double> picard, full;
    for (PetscInt r = 0; r < repeat; ++r) {
      picard.push_back(timed(false));
      full.push_back(timed(true));
    }
    PetscPrintf(PETSC_COMM_WORLD, "grid %d x %d x %d, %d rows\n", (int)cells[0], (int)cells[1], (int)cells[2], (int)rows);
    auto line = [&](const char *what, double best, double med) {
      PetscPrintf(PETSC_COMM_WORLD, "%-34s best %8.4f s  median %8.4f s  %6.2f Mrows/s (best)\n", what, best, med,
                  rows / best / 1e6);
    };
    line("first assembly (creates matrix)", first, first);
    if (repeat > 0) {
      line("Picard re-assembly (Variable part)", *std::min_element(picard.begin(), picard.end()), median(picard));
      line("full re-assembly (medium changed)", *std::min_element(full.begin(), full.end()), median(full));
    }
    MatDestroy(&A);
    VecDestroy(&state);
    VecDestroy(&stateLocal);
    VecDestroy(&b);
  }
  PetscFinalize();
  return 0;
}
