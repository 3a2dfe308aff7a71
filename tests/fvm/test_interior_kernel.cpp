// The interior kernel (StaggeredAssembler's direct-offset rows for cells away from the
// inlet, the outlet and rank edges, including those on slip and wall sides) against the
// general emitter it stands in for: A and b from both, for every convection scheme,
// steady and transient, at the first assembly at a Picard re-assembly with a new
// iterate and at a full one, on a medium where every field varies; on two grids, wall
// y with periodic z, and slip y with wall z. And the kernel's share of the rows against
// a count from the ownership ranges.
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

// The rows the kernel should give on this rank, counted from the ownership ranges: a
// cell away from the x ends of its range, and in y and z either away from its range's
// ends or, at a non-periodic side of three cells or more, on the domain's own side with
// the next layer owned; all four of its rows but a wall-normal dummy's.
PetscInt expectedKernelRows(const mesh::Grid &grid) {
  PetscInt os[3], om[3], N[3];
  DMDAGetCorners(grid.dm(), &os[0], &os[1], &os[2], &om[0], &om[1], &om[2]);
  for (int d = 0; d < 3; ++d) N[d] = grid.cells()[d];
  PetscInt rows = 0;
  for (PetscInt k = os[2]; k < os[2] + om[2]; ++k)
    for (PetscInt j = os[1]; j < os[1] + om[1]; ++j)
      for (PetscInt i = os[0] + 1; i < os[0] + om[0] - 1; ++i) {
        const PetscInt c[3] = {i, j, k};
        bool ok = true;
        int dummies = 0;
        for (int d = 1; d < 3; ++d) {
          const bool inside = c[d] > os[d] && c[d] < os[d] + om[d] - 1;
          const bool side = !grid.periodic(d) && N[d] >= 3 && om[d] >= 2 &&
                            ((c[d] == 0 && os[d] == 0) || (c[d] == N[d] - 1 && os[d] + om[d] == N[d]));
          ok = ok && (inside || side);
          dummies += !grid.periodic(d) && c[d] == N[d] - 1;
        }
        if (ok) rows += 4 - dummies;
      }
  return rows;
}

void compareOn(Checker &ck, mesh::SideKind sideY, mesh::SideKind sideZ, const char *sides) {
  {
    mesh::GridSpec g;
    g.cells = {13, 9, 8};
    g.length = {0.013, 0.006, 0.004};
    g.sideY = sideY;
    g.sideZ = sideZ;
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
          std::snprintf(what, sizeof what, "%s: %s, %s, %s: A, kernel vs general emitter (max rel.)", sides, name,
                        dt > 0 ? "transient" : "steady", passName[pass]);
          ck.below(what, dm, 1e-14);
          std::snprintf(what, sizeof what, "%s: %s, %s, %s: b, kernel vs general emitter (max rel.)", sides, name,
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
    // The comparison means something only if the kernel gave rows (on every rank here),
    // and the ones it should: a side cell it gave back to the emitter would not show above.
    PetscInt least = interior;
    MPI_Allreduce(&interior, &least, 1, MPIU_INT, MPI_MIN, PETSC_COMM_WORLD);
    char what[160];
    std::snprintf(what, sizeof what, "%s: fewest interior-kernel rows on a rank", sides);
    ck.above(what, (double)least, 4);
    const PetscInt expected = expectedKernelRows(grid), miss = std::abs(interior - expected);
    PetscInt worst = miss;
    MPI_Allreduce(&miss, &worst, 1, MPIU_INT, MPI_MAX, PETSC_COMM_WORLD);
    std::snprintf(what, sizeof what, "%s: interior-kernel rows minus the count from the ownership ranges (worst rank)",
                  sides);
    ck.equal(what, (double)worst, 0);
    VecDestroy(&it);
    VecDestroy(&itLocal);
    VecDestroy(&oldLocal);
  }
}
} // namespace

int main(int argc, char **argv) {
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  Checker ck;
  compareOn(ck, mesh::SideKind::Wall, mesh::SideKind::Periodic, "wall y, periodic z");
  compareOn(ck, mesh::SideKind::Slip, mesh::SideKind::Wall, "slip y, wall z");
  const int rc = ck.finish();
  PetscFinalize();
  return rc;
}
