#include "fvm/FlowDiagnostics.h"
#include "fvm/Boundary.h"
#include "fvm/Slots.h"
#include "mesh/GhostedCells.h"
#include "sys/PetscError.h"
#include <cmath>

namespace fvm {

std::vector<double> planeMeanPressure(const mesh::Grid &grid, Vec state) {
  const auto N = grid.cells();
  std::vector<double> sum(N[0], 0.0), out(N[0], 0.0);
  PetscScalar ****x;
  sys::petscCheck(DMDAVecGetArrayDOFRead(grid.dm(), state, &x), "DMDAVecGetArrayDOFRead");
  auto s = grid.ownedStart(), c = grid.ownedCount();
  for (PetscInt k = s[2]; k < s[2] + c[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + c[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + c[0]; ++i) sum[i] += x[k][j][i][3];
  sys::petscCheck(DMDAVecRestoreArrayDOFRead(grid.dm(), state, &x), "DMDAVecRestoreArrayDOFRead");
  sys::petscCheck(MPI_Allreduce(sum.data(), out.data(), N[0], MPI_DOUBLE, MPI_SUM, grid.decomposition().comm()),
                  "MPI_Allreduce");
  for (auto &v : out) v /= double(N[1]) * N[2];
  return out;
}

double inletPressure(const std::vector<double> &m) {
  return m.size() > 1 ? 1.5 * m[0] - 0.5 * m[1] : m[0];
}

namespace {
// Ghosted access to the state and the medium with the operator's indexing and clamping
// (mesh::GhostedCells; the medium's DMDA has the grid's layout). Flat arrays: the 4-d
// pointer arrays cost three dependent loads per value and an allocation each to set up.
struct View : mesh::GhostedCells {
  const mesh::Grid &g;
  const Boundary bnd;
  Vec sl = nullptr, ml = nullptr;
  const PetscScalar *x = nullptr, *m = nullptr;
  View(const mesh::Grid &grid, const Medium &medium, Vec state) : mesh::GhostedCells(grid), g(grid), bnd(grid) {
    sys::petscCheck(DMGetLocalVector(g.dm(), &sl), "DMGetLocalVector");
    sys::petscCheck(DMGlobalToLocal(g.dm(), state, INSERT_VALUES, sl), "DMGlobalToLocal");
    ml = medium.ghosted();
    sys::petscCheck(VecGetArrayRead(sl, &x), "VecGetArrayRead");
    sys::petscCheck(VecGetArrayRead(ml, &m), "VecGetArrayRead");
  }
  ~View() {
    VecRestoreArrayRead(sl, &x);
    VecRestoreArrayRead(ml, &m);
    DMRestoreLocalVector(g.dm(), &sl);
  }
  // Unknown d (0-2 face velocities, 3 pressure) of cell (i,j,k), which may be a ghost.
  double u(int d, PetscInt i, PetscInt j, PetscInt k) const { return x[slotIndex(cellLocal(i, j, k), d)]; }
  double medium(int comp, PetscInt i, PetscInt j, PetscInt k) const {
    return m[cellLocal(i, j, k) * kMediumDof + comp];
  }
  double n(PetscInt i, PetscInt j, PetscInt k) const {
    PetscInt c[3] = {i, j, k};
    clampCell(c);
    return medium(kN, c[0], c[1], c[2]);
  }
  // Superficial flux density n u on the +d face of cell (i,j,k) (m/s).
  double faceFlux(const StaggeredAssembler &a, int d, PetscInt i, PetscInt j, PetscInt k) const {
    const PetscInt c[3] = {i, j, k};
    PetscInt f = c[d] + 1;
    switch (bnd.normalFace(d, f)) {
    case Boundary::Normal::Zero: return 0.0;
    case Boundary::Normal::Inlet: return a.boundary().inletSuperficial(g.centre(1, j), g.centre(2, k));
    case Boundary::Normal::Stored: break;
    }
    PetscInt hi[3] = {i, j, k};
    hi[d] += 1;
    const double nf = 0.5 * (n(i, j, k) + n(hi[0], hi[1], hi[2]));
    return nf * u(d, i, j, k);
  }
  // Interstitial velocity d on face f (along d) of the cells (i, j, k) along d.
  double faceVelocity(const StaggeredAssembler &a, int d, PetscInt i, PetscInt j, PetscInt k, PetscInt f) const {
    switch (bnd.normalFace(d, f)) {
    case Boundary::Normal::Zero: return 0.0;
    case Boundary::Normal::Inlet: return a.inletVelocity(j, k, n(0, j, k));
    case Boundary::Normal::Stored: break;
    }
    PetscInt q[3] = {i, j, k};
    q[d] = f - 1;
    return u(d, q[0], q[1], q[2]);
  }
};
} // namespace

double maxDivergence(const StaggeredAssembler &asmb, const mesh::Grid &grid, const Medium &medium, Vec state) {
  View v(grid, medium, state);
  double worst = 0;
  const double h[3] = {grid.h(0), grid.h(1), grid.h(2)};
  const PetscInt sx = kMediumDof, sy = v.gm[0] * kMediumDof, sz = v.gm[0] * v.gm[1] * kMediumDof;
  auto s = grid.ownedStart(), c = grid.ownedCount();
  for (PetscInt k = s[2]; k < s[2] + c[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + c[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + c[0]; ++i) {
        double div;
        if (i > 0 && i + 1 < v.N[0] && j > 0 && j + 1 < v.N[1] && k > 0 && k + 1 < v.N[2]) {
          // Away from every side no face is known and no neighbour is clamped: faceFlux's
          // arithmetic on direct offsets (same operations, same order).
          const PetscInt lc = v.cellLocal(i, j, k);
          const PetscScalar *n = v.m + lc * kMediumDof + kN, *x = v.x + slotIndex(lc, kSlotU);
          const double n0 = n[0];
          div = (0.5 * (n0 + n[sx]) * x[kSlotU] - 0.5 * (n[-sx] + n0) * x[kSlotU - kSlots]) / h[0] +
                (0.5 * (n0 + n[sy]) * x[kSlotV] - 0.5 * (n[-sy] + n0) * x[kSlotV - kSlots * v.gm[0]]) / h[1] +
                (0.5 * (n0 + n[sz]) * x[kSlotW] - 0.5 * (n[-sz] + n0) * x[kSlotW - kSlots * v.gm[0] * v.gm[1]]) / h[2];
        } else {
          div = (v.faceFlux(asmb, 0, i, j, k) - v.faceFlux(asmb, 0, i - 1, j, k)) / h[0] +
                (v.faceFlux(asmb, 1, i, j, k) - v.faceFlux(asmb, 1, i, j - 1, k)) / h[1] +
                (v.faceFlux(asmb, 2, i, j, k) - v.faceFlux(asmb, 2, i, j, k - 1)) / h[2];
        }
        div -= v.medium(kMassSource, i, j, k);
        worst = std::max(worst, std::fabs(div));
      }
  double out;
  sys::petscCheck(MPI_Allreduce(&worst, &out, 1, MPI_DOUBLE, MPI_MAX, grid.decomposition().comm()), "MPI_Allreduce");
  return out;
}

std::vector<double> planeFlux(const StaggeredAssembler &asmb, const mesh::Grid &grid, const Medium &medium,
                              Vec state) {
  View v(grid, medium, state);
  const auto N = grid.cells();
  std::vector<double> sum(N[0] + 1, 0.0), out(N[0] + 1, 0.0);
  auto s = grid.ownedStart(), c = grid.ownedCount();
  const double area = grid.h(1) * grid.h(2);
  for (PetscInt k = s[2]; k < s[2] + c[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + c[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + c[0]; ++i) {
        if (i == 0) sum[0] += area * v.faceFlux(asmb, 0, -1, j, k);
        sum[i + 1] += area * v.faceFlux(asmb, 0, i, j, k);
      }
  sys::petscCheck(MPI_Allreduce(sum.data(), out.data(), N[0] + 1, MPI_DOUBLE, MPI_SUM, grid.decomposition().comm()),
                  "MPI_Allreduce");
  return out;
}

CellFields::CellFields(const mesh::Grid &grid) {
  dm3 = grid.createCompatible(3);
  dm1 = grid.createCompatible(1);
  sys::petscCheck(DMCreateGlobalVector(dm3, &velocity), "DMCreateGlobalVector");
  sys::petscCheck(DMCreateGlobalVector(dm1, &pressure), "DMCreateGlobalVector");
  sys::petscCheck(DMCreateGlobalVector(dm1, &porosity), "DMCreateGlobalVector");
  sys::petscCheck(PetscObjectSetName((PetscObject)velocity, "velocity"), "PetscObjectSetName");
  sys::petscCheck(PetscObjectSetName((PetscObject)pressure, "pressure"), "PetscObjectSetName");
  sys::petscCheck(PetscObjectSetName((PetscObject)porosity, "porosity"), "PetscObjectSetName");
}

CellFields::~CellFields() {
  VecDestroy(&velocity);
  VecDestroy(&pressure);
  VecDestroy(&porosity);
  DMDestroy(&dm3);
  DMDestroy(&dm1);
}

void CellFields::fill(const StaggeredAssembler &asmb, const mesh::Grid &grid, const Medium &medium, Vec state) {
  View v(grid, medium, state);
  PetscScalar ****u, ***p, ***n;
  sys::petscCheck(DMDAVecGetArrayDOF(dm3, velocity, &u), "DMDAVecGetArrayDOF");
  sys::petscCheck(DMDAVecGetArray(dm1, pressure, &p), "DMDAVecGetArray");
  sys::petscCheck(DMDAVecGetArray(dm1, porosity, &n), "DMDAVecGetArray");
  auto s = grid.ownedStart(), c = grid.ownedCount();
  for (PetscInt k = s[2]; k < s[2] + c[2]; ++k)
    for (PetscInt j = s[1]; j < s[1] + c[1]; ++j)
      for (PetscInt i = s[0]; i < s[0] + c[0]; ++i) {
        const double nc = v.n(i, j, k);
        // Interstitial velocity at the centre: mean of the two face velocities.
        const PetscInt c3[3] = {i, j, k};
        for (int d = 0; d < 3; ++d)
          u[k][j][i][d] = 0.5 * (v.faceVelocity(asmb, d, i, j, k, c3[d]) + v.faceVelocity(asmb, d, i, j, k, c3[d] + 1));
        p[k][j][i] = v.u(3, i, j, k);
        n[k][j][i] = nc;
      }
  sys::petscCheck(DMDAVecRestoreArrayDOF(dm3, velocity, &u), "DMDAVecRestoreArrayDOF");
  sys::petscCheck(DMDAVecRestoreArray(dm1, pressure, &p), "DMDAVecRestoreArray");
  sys::petscCheck(DMDAVecRestoreArray(dm1, porosity, &n), "DMDAVecRestoreArray");
}

std::vector<double> gatherNatural(DM dm, Vec v, int comp) {
  Vec nat, seq;
  sys::petscCheck(DMDACreateNaturalVector(dm, &nat), "DMDACreateNaturalVector");
  sys::petscCheck(DMDAGlobalToNaturalBegin(dm, v, INSERT_VALUES, nat), "DMDAGlobalToNaturalBegin");
  sys::petscCheck(DMDAGlobalToNaturalEnd(dm, v, INSERT_VALUES, nat), "DMDAGlobalToNaturalEnd");
  VecScatter sc;
  sys::petscCheck(VecScatterCreateToZero(nat, &sc, &seq), "VecScatterCreateToZero");
  sys::petscCheck(VecScatterBegin(sc, nat, seq, INSERT_VALUES, SCATTER_FORWARD), "VecScatterBegin");
  sys::petscCheck(VecScatterEnd(sc, nat, seq, INSERT_VALUES, SCATTER_FORWARD), "VecScatterEnd");
  PetscInt dof;
  sys::petscCheck(DMDAGetInfo(dm, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, &dof, nullptr, nullptr,
                              nullptr, nullptr, nullptr),
                  "DMDAGetInfo");
  std::vector<double> out;
  PetscInt n;
  sys::petscCheck(VecGetSize(seq, &n), "VecGetSize");
  const PetscScalar *a;
  sys::petscCheck(VecGetArrayRead(seq, &a), "VecGetArrayRead");
  for (PetscInt i = comp; i < n; i += dof) out.push_back(a[i]);
  sys::petscCheck(VecRestoreArrayRead(seq, &a), "VecRestoreArrayRead");
  sys::petscCheck(VecScatterDestroy(&sc), "VecScatterDestroy");
  sys::petscCheck(VecDestroy(&seq), "VecDestroy");
  sys::petscCheck(VecDestroy(&nat), "VecDestroy");
  return out;
}

} // namespace fvm
