#include "fvm/DarcyStart.h"
#include "fvm/Boundary.h"
#include "fvm/Medium.h"
#include "fvm/Slots.h"
#include "mesh/GhostedCells.h"
#include "sys/PetscError.h"
#include <vector>

namespace fvm {

// L's face coefficient between ghosted cells a and b (a == b: the outlet's half face),
// from the medium as BrinkmanSchur::update forms it (series resistance beta/n^2).
struct DarcyStart::FaceMobility {
  const PetscScalar *med;
  const BrinkmanSchur &L;
  double n(PetscInt lc) const { return med[lc * kMediumDof + kN]; }
  double res(PetscInt lc) const {
    const double nc = med[lc * kMediumDof + kN];
    return med[lc * kMediumDof + kBeta] / (nc * nc);
  }
  double operator()(PetscInt a, PetscInt b) const { return L.mobility(n(a), n(b), res(a), res(b), 0.0); }
};

DarcyStart::DarcyStart(const mesh::Grid &grid, const StaggeredAssembler &asmb, double pfmgContrast, double rtol,
                       int maxIt)
    : grid_(grid), asm_(asmb), pfmgContrast_(pfmgContrast) {
  sys::petscCheck(KSPCreate(grid_.decomposition().comm(), &ksp_), "KSPCreate");
  sys::petscCheck(KSPSetOptionsPrefix(ksp_, "darcy_"), "KSPSetOptionsPrefix");
  sys::petscCheck(KSPSetType(ksp_, KSPCG), "KSPSetType");
  sys::petscCheck(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
  sys::petscCheck(KSPSetTolerances(ksp_, rtol, 0.0, PETSC_DEFAULT, maxIt), "KSPSetTolerances");
  // the plane-averaged solution (planeAveragedGuess)
  sys::petscCheck(KSPSetInitialGuessNonzero(ksp_, PETSC_TRUE), "KSPSetInitialGuessNonzero");
  sys::petscCheck(KSPSetFromOptions(ksp_), "KSPSetFromOptions");
}

DarcyStart::~DarcyStart() { KSPDestroy(&ksp_); }

DarcyStart::Result DarcyStart::compute(Vec mediumLocal, Vec state, const BrinkmanSchur *shared) const {
  Result out;
  // L without convection, steady, and the inner preconditioner the Schur block would choose.
  std::unique_ptr<BrinkmanSchur> own;
  if (!shared || !shared->holdsDarcyOperator()) {
    own = std::make_unique<BrinkmanSchur>(grid_, asm_.fluid(), pfmgContrast_);
    own->allowStructured(true);
    own->setConvectionRate(0.0);
    own->update(mediumLocal, 0.0);
    shared = own.get();
  }
  const BrinkmanSchur &darcy = *shared;
  Mat L = darcy.operatorL();
  Vec p, s;
  sys::petscCheck(MatCreateVecs(L, &p, &s), "MatCreateVecs");

  const mesh::GhostedCells G(grid_);
  const Boundary bnd(grid_);
  const mesh::Int3 st = grid_.ownedStart(), cnt = grid_.ownedCount();
  const double h[3] = {grid_.h(0), grid_.h(1), grid_.h(2)};
  const FlowBoundary &bc = asm_.boundary();
  const PetscScalar *med;
  sys::petscCheck(VecGetArrayRead(mediumLocal, &med), "VecGetArrayRead");
  const FaceMobility w{med, darcy};
  auto n = [&w](PetscInt lc) { return w.n(lc); };
  const PetscInt nx = G.N[0];
  const double h2 = h[0] * h[0];
  // Per x-plane, for the start of the CG (planeAveragedGuess): the sums of L's x-face
  // coefficients between planes i and i+1, of the outlet's half-face ones, and of s.
  std::vector<double> sums(3 * (size_t)nx, 0.0);
  double *face = sums.data(), *outlet = face + nx, *source = outlet + nx;
  {
    // s: the cell's net outflow must equal q V; the inlet face brings U_inlet(y, z), the
    // outlet face (p_out at h/2, as in L) adds 2 w p_out / h^2.
    PetscScalar *sv;
    sys::petscCheck(VecGetArrayWrite(s, &sv), "VecGetArrayWrite");
    PetscInt row = 0;
    for (PetscInt k = st[2]; k < st[2] + cnt[2]; ++k)
      for (PetscInt j = st[1]; j < st[1] + cnt[1]; ++j)
        for (PetscInt i = st[0]; i < st[0] + cnt[0]; ++i, ++row) {
          const PetscInt lc = G.cellLocal(i, j, k);
          double v = med[lc * kMediumDof + kMassSource];
          if (bnd.pressureFace(0, -1, i) == Boundary::Face::Closed) // the inlet's known flux
            v += bc.inletSuperficial(grid_.centre(1, j), grid_.centre(2, k)) / h[0];
          if (bnd.pressureFace(0, 1, i) == Boundary::Face::Open) face[i] += w(lc, G.cellLocal(i + 1, j, k)) / h2;
          else {
            const double wo = w(lc, lc);
            v += 2 * wo * bc.outletPressure / h2;
            outlet[i] += 2 * wo / h2;
          }
          sv[row] = v;
          source[i] += v;
        }
    sys::petscCheck(VecRestoreArrayWrite(s, &sv), "VecRestoreArrayWrite");
  }
  sys::petscCheck(
      MPI_Allreduce(MPI_IN_PLACE, sums.data(), (int)sums.size(), MPI_DOUBLE, MPI_SUM, grid_.decomposition().comm()),
      "MPI_Allreduce");
  planeAveragedGuess(face, outlet, source, p);
  PC pc;
  sys::petscCheck(KSPGetPC(darcy.inner(), &pc), "KSPGetPC");
  sys::petscCheck(KSPSetPC(ksp_, pc), "KSPSetPC"); // set up by update(); L has not changed since
  sys::petscCheck(KSPSetOperators(ksp_, L, L), "KSPSetOperators");
  const PetscErrorCode ierr = KSPSolve(ksp_, s, p);
  KSPConvergedReason reason = KSP_DIVERGED_PC_FAILED;
  PetscInt its = 0;
  if (!ierr) {
    sys::petscCheck(KSPGetConvergedReason(ksp_, &reason), "KSPGetConvergedReason");
    sys::petscCheck(KSPGetIterationNumber(ksp_, &its), "KSPGetIterationNumber");
  }
  { // let go of L and the preconditioner, which belong to the Schur block (KSPReset would reset a shared PC)
    PC none;
    sys::petscCheck(PCCreate(grid_.decomposition().comm(), &none), "PCCreate");
    sys::petscCheck(KSPSetPC(ksp_, none), "KSPSetPC");
    sys::petscCheck(PCDestroy(&none), "PCDestroy");
  }
  out.iterations = (int)its;
  out.converged = !ierr && reason > 0;
  if (out.converged) {
    // Pressure into the state, then every face velocity from it (neighbours' pressures
    // ghosted): n_f u_f = -w_f (p_hi - p_lo) / h; the outlet face against p_out at h/2;
    // wall-normal faces (the dummies) 0.
    DM dm = grid_.dm();
    sys::petscCheck(VecSet(state, 0.0), "VecSet");
    {
      PetscScalar *x;
      const PetscScalar *pv;
      PetscInt np;
      sys::petscCheck(VecGetLocalSize(p, &np), "VecGetLocalSize");
      sys::petscCheck(VecGetArray(state, &x), "VecGetArray");
      sys::petscCheck(VecGetArrayRead(p, &pv), "VecGetArrayRead");
      for (PetscInt c = 0; c < np; ++c) x[slotIndex(c, kSlotP)] = pv[c];
      sys::petscCheck(VecRestoreArrayRead(p, &pv), "VecRestoreArrayRead");
      sys::petscCheck(VecRestoreArray(state, &x), "VecRestoreArray");
    }
    Vec local;
    sys::petscCheck(DMGetLocalVector(dm, &local), "DMGetLocalVector");
    sys::petscCheck(DMGlobalToLocal(dm, state, INSERT_VALUES, local), "DMGlobalToLocal");
    const PetscScalar *xl;
    PetscScalar *x;
    sys::petscCheck(VecGetArrayRead(local, &xl), "VecGetArrayRead");
    sys::petscCheck(VecGetArray(state, &x), "VecGetArray");
    PetscInt cell = 0;
    for (PetscInt k = st[2]; k < st[2] + cnt[2]; ++k)
      for (PetscInt j = st[1]; j < st[1] + cnt[1]; ++j)
        for (PetscInt i = st[0]; i < st[0] + cnt[0]; ++i, ++cell) {
          const PetscInt c3[3] = {i, j, k}, lc = G.cellLocal(c3);
          const double pc = xl[slotIndex(lc, kSlotP)];
          for (int c = 0; c < 3; ++c) {
            double u = 0.0; // a closed face: known, 0
            const Boundary::Face face = bnd.pressureFace(c, 1, c3[c]);
            if (face == Boundary::Face::Open) {
              PetscInt q[3] = {i, j, k};
              ++q[c]; // periodic: the ghosted layout wraps
              const PetscInt lq = G.cellLocal(q);
              u = -w(lc, lq) * (xl[slotIndex(lq, kSlotP)] - pc) / h[c] / (0.5 * (n(lc) + n(lq)));
            } else if (face == Boundary::Face::Pressure) {
              u = w(lc, lc) * (pc - bc.outletPressure) / (0.5 * h[c]) / n(lc);
            }
            x[slotIndex(cell, c)] = u;
          }
        }
    sys::petscCheck(VecRestoreArray(state, &x), "VecRestoreArray");
    sys::petscCheck(VecRestoreArrayRead(local, &xl), "VecRestoreArrayRead");
    sys::petscCheck(DMRestoreLocalVector(dm, &local), "DMRestoreLocalVector");
  }
  sys::petscCheck(VecRestoreArrayRead(mediumLocal, &med), "VecRestoreArrayRead");
  sys::petscCheck(VecDestroy(&p), "VecDestroy");
  sys::petscCheck(VecDestroy(&s), "VecDestroy");
  return out;
}

// The x-plane means of L p = s: summed over a plane, L's rows couple plane i only to
// planes i-1 and i+1 through the sums of their x-face coefficients (the y and z fluxes
// of a plane-uniform p cancel), a tridiagonal system every rank solves whole. Its
// solution P_i, spread over each plane, is exact where the medium, the inflow and the
// mass source vary only along x (a slab, a uniform box: the conjugate gradients then
// have nothing left to do), and carries the mean pressure drop otherwise, leaving CG
// only the three-dimensional part. The test stays ||L p - s|| <= rtol ||s|| (PETSc's
// default with a nonzero guess).
void DarcyStart::planeAveragedGuess(const double *face, const double *outlet, const double *source, Vec p) const {
  const mesh::Int3 st = grid_.ownedStart(), cnt = grid_.ownedCount();
  const PetscInt nx = grid_.cells()[0];
  // Thomas: row i is (face[i-1] + face[i] + outlet[i]) P_i - face[i-1] P_{i-1} - face[i] P_{i+1} = source[i]
  std::vector<double> up(nx), rhs(nx), P(nx);
  for (PetscInt i = 0; i < nx; ++i) {
    const double lower = i > 0 ? face[i - 1] : 0.0, upper = i + 1 < nx ? face[i] : 0.0;
    const double pivot = lower + upper + outlet[i] - (i > 0 ? lower * up[i - 1] : 0.0);
    up[i] = upper / pivot;
    rhs[i] = (source[i] + (i > 0 ? lower * rhs[i - 1] : 0.0)) / pivot;
  }
  for (PetscInt i = nx - 1; i >= 0; --i) P[i] = rhs[i] + (i + 1 < nx ? up[i] * P[i + 1] : 0.0);
  PetscScalar *pv;
  sys::petscCheck(VecGetArrayWrite(p, &pv), "VecGetArrayWrite");
  PetscInt row = 0;
  for (PetscInt k = st[2]; k < st[2] + cnt[2]; ++k)
    for (PetscInt j = st[1]; j < st[1] + cnt[1]; ++j)
      for (PetscInt i = st[0]; i < st[0] + cnt[0]; ++i) pv[row++] = P[i];
  sys::petscCheck(VecRestoreArrayWrite(p, &pv), "VecRestoreArrayWrite");
}

} // namespace fvm
