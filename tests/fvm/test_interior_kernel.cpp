// The interior kernel (StaggeredAssembler's direct-offset rows for cells away from
// boundaries and rank edges) against the general emitter it stands in for: A and b
// from both, for every convection scheme, steady and transient, at the first assembly
// at a Picard re-assembly with a new iterate and at a full one, on a medium where every
// field varies.
// They must agree to round-off (they are built to agree bit for bit).
#include "FlowCase.h"
#include <petscdmda.h>

using namespace testing_fp;

namespace {
// A smooth field that is not symmetric in any direction, so a swapped neighbour shows.
double wave(double x, double y, double z, double a, double b, double c) {
  return std::sin(a * x + 0.3) * std::cos(b * y + 0.7) + 0.5 * std::sin(c * z + 1.1) + 0.1 * x * y;
}

void fillState(const mesh::Grid &grid, Vec x, double phase) {
  PetscScalar ****v;
  DMDAVecGetArrayDOF(grid.dm(), x, &v);
  auto s = grid.ownedStart(), c = grid.ownedCount();
  for (PetscInt k = s[2]; k < s[2] + c[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + c[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + c[0]; ++i)
        for (int d = 0; d < 4; ++d)
          v[k][j][i][d] = 0.01 * (d == 0) + 0.004 * wave(0.7 * i + phase, 0.9 * j + d, 1.3 * k, 0.8, 1.1, 0.6);
  DMDAVecRestoreArrayDOF(grid.dm(), x, &v);
}

struct Assembled {
  Mat A = nullptr;
  Vec b = nullptr;
};

// max |a - b| / max |a| over the matrix entries and over the right-hand side.
void compare(const Assembled &a, const Assembled &g, double &matDiff, double &rhsDiff) {
  Mat D;
  MatDuplicate(g.A, MAT_COPY_VALUES, &D);
  MatAXPY(D, -1.0, a.A, DIFFERENT_NONZERO_PATTERN);
  PetscReal dn, an;
  MatNorm(D, NORM_MAX, &dn);
  MatNorm(g.A, NORM_MAX, &an);
  matDiff = dn / an;
  MatDestroy(&D);
  Vec e;
  VecDuplicate(g.b, &e);
  VecWAXPY(e, -1.0, a.b, g.b);
  VecNorm(e, NORM_INFINITY, &dn);
  VecNorm(g.b, NORM_INFINITY, &an);
  rhsDiff = dn / an;
  VecDestroy(&e);
}
} // namespace

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  Checker ck;
  {
    mesh::GridSpec g;
    g.cells = {13, 9, 8};
    g.length = {0.013, 0.006, 0.004};
    g.sideY = mesh::SideKind::Wall;
    g.sideZ = mesh::SideKind::Periodic;
    mesh::Grid grid(PETSC_COMM_WORLD, g, 4);
    fvm::Medium medium(grid);
    medium.forEachCell([](double x, double y, double z, PetscScalar *v) {
      const double X = x / 0.013, Y = y / 0.006, Z = z / 0.004;
      v[fvm::kN] = 0.55 + 0.35 * (0.5 + 0.5 * wave(6 * X, 5 * Y, 6.28 * Z, 1.0, 1.0, 1.0)) / 1.3;
      v[fvm::kNOld] = v[fvm::kN] * (1 + 0.05 * std::sin(9 * X));
      v[fvm::kBeta] = 1e4 * (1.5 + wave(4 * X, 3 * Y, 6.28 * Z, 1.2, 0.8, 1.0));
      for (int c = 0; c < 3; ++c) {
        v[fvm::kBetaUp + c] = 30 * wave(3 * X + c, 2 * Y, 6.28 * Z, 1.0, 1.3, 1.0);
        v[fvm::kForce + c] = 5 * wave(2 * X, 4 * Y + c, 6.28 * Z, 0.9, 1.0, 1.0);
      }
      v[fvm::kMassSource] = 1e-3 * wave(5 * X, 2 * Y, 6.28 * Z, 1.0, 1.0, 1.0);
    });
    fvm::FlowBoundary bc;
    bc.inletSuperficial = [](double y, double z) { return 0.01 * (1 + 0.3 * std::sin(500 * y + 800 * z)); };
    Vec medLocal = medium.ghosted(), it, itLocal, oldLocal;
    DMCreateGlobalVector(grid.dm(), &it);
    DMCreateLocalVector(grid.dm(), &itLocal);
    DMCreateLocalVector(grid.dm(), &oldLocal);
    fillState(grid, it, 0.0);
    DMGlobalToLocal(grid.dm(), it, INSERT_VALUES, oldLocal);
    using Scheme = fvm::FluidProperties::Convection;
    const std::pair<Scheme, const char *> schemes[] = {
        {Scheme::Hybrid, "hybrid"}, {Scheme::Central, "central"}, {Scheme::CentralDeferred, "central-deferred"}};
    PetscInt interior = 0;
    for (const auto &[scheme, name] : schemes)
      for (double dt : {0.0, 2e-3}) {
        // rho 1000 with cell Peclet numbers across 2, so the hybrid blend is exercised on both sides
        fvm::FluidProperties fluid{1000.0, 4e-3, true, scheme};
        fvm::StaggeredAssembler kernel(grid, fluid, bc, true), general(grid, fluid, bc, false);
        Assembled a, gen;
        DMCreateGlobalVector(grid.dm(), &a.b);
        VecDuplicate(a.b, &gen.b);
        // the first assembly, a Picard re-assembly (Variable part), a full one (medium changed)
        const char *passName[3] = {"first assembly", "re-assembly", "full re-assembly"};
        for (int pass = 0; pass < 3; ++pass) {
          fillState(grid, it, 0.4 * pass);
          DMGlobalToLocal(grid.dm(), it, INSERT_VALUES, itLocal);
          fvm::AssemblyState st{medLocal, itLocal, dt > 0 ? oldLocal : nullptr, dt};
          kernel.assemble(a.A, a.b, st, pass != 1);
          general.assemble(gen.A, gen.b, st, pass != 1);
          double dm, db;
          compare(a, gen, dm, db);
          char what[160];
          std::snprintf(what, sizeof what, "%s, %s, %s: A, kernel vs general emitter (max rel.)", name,
                        dt > 0 ? "transient" : "steady", passName[pass]);
          ck.below(what, dm, 1e-14);
          std::snprintf(what, sizeof what, "%s, %s, %s: b, kernel vs general emitter (max rel.)", name,
                        dt > 0 ? "transient" : "steady", passName[pass]);
          ck.below(what, db, 1e-14);
          if (general.interiorRows() != 0) ck.equal("general emitter: interior-kernel rows", (double)general.interiorRows(), 0);
        }
        interior = kernel.interiorRows();
        MatDestroy(&a.A);
        MatDestroy(&gen.A);
        VecDestroy(&a.b);
        VecDestroy(&gen.b);
      }
    // The comparison means something only if the kernel gave rows (on every rank here).
    PetscInt least = interior;
    MPI_Allreduce(&interior, &least, 1, MPIU_INT, MPI_MIN, PETSC_COMM_WORLD);
    ck.above("fewest interior-kernel rows on a rank", (double)least, 4);
    VecDestroy(&it);
    VecDestroy(&itLocal);
    VecDestroy(&oldLocal);
  }
  const int rc = ck.finish();
  PetscFinalize();
  return rc;
}
