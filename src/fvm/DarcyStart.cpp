#include "fvm/DarcyStart.h"
#include "fvm/Boundary.h"
#include "fvm/Medium.h"
#include "fvm/Slots.h"
#include "mesh/GhostedCells.h"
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
  KSPCreate(grid_.decomposition().comm(), &ksp_);
  KSPSetOptionsPrefix(ksp_, "darcy_");
  KSPSetType(ksp_, KSPCG);
  KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED);
  KSPSetTolerances(ksp_, rtol, 0.0, PETSC_DEFAULT, maxIt);
  KSPSetInitialGuessNonzero(ksp_, PETSC_TRUE); // the plane-averaged solution (planeAveragedGuess)
  KSPSetFromOptions(ksp_);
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
  MatCreateVecs(L, &p, &s);

  const mesh::GhostedCells G(grid_);
  const Boundary bnd(grid_);
  const mesh::Int3 st = grid_.ownedStart(), cnt = grid_.ownedCount();
  const double h[3] = {grid_.h(0), grid_.h(1), grid_.h(2)};
  const FlowBoundary &bc = asm_.boundary();
  const PetscScalar *med;
  VecGetArrayRead(mediumLocal, &med);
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
    VecGetArrayWrite(s, &sv);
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
    VecRestoreArrayWrite(s, &sv);
  }
  MPI_Allreduce(MPI_IN_PLACE, sums.data(), (int)sums.size(), MPI_DOUBLE, MPI_SUM, grid_.decomposition().comm());
  planeAveragedGuess(face, outlet, source, p);
  PC pc;
  KSPGetPC(darcy.inner(), &pc);
  KSPSetPC(ksp_, pc); // set up by update(); L has not changed since
  KSPSetOperators(ksp_, L, L);
  const PetscErrorCode ierr = KSPSolve(ksp_, s, p);
  KSPConvergedReason reason = KSP_DIVERGED_PC_FAILED;
  PetscInt its = 0;
  if (!ierr) {
    KSPGetConvergedReason(ksp_, &reason);
    KSPGetIterationNumber(ksp_, &its);
  }
  { // let go of L and the preconditioner, which belong to the Schur block (KSPReset would reset a shared PC)
    PC none;
    PCCreate(grid_.decomposition().comm(), &none);
    KSPSetPC(ksp_, none);
    PCDestroy(&none);
  }
  out.iterations = (int)its;
  out.converged = !ierr && reason > 0;
  if (out.converged) {
    // Pressure into the state, then every face velocity from it (neighbours' pressures
    // ghosted): n_f u_f = -w_f (p_hi - p_lo) / h; the outlet face against p_out at h/2;
    // wall-normal faces (the dummies) 0.
    DM dm = grid_.dm();
    VecSet(state, 0.0);
    {
      PetscScalar *x;
      const PetscScalar *pv;
      PetscInt np;
      VecGetLocalSize(p, &np);
      VecGetArray(state, &x);
      VecGetArrayRead(p, &pv);
      for (PetscInt c = 0; c < np; ++c) x[slotIndex(c, kSlotP)] = pv[c];
      VecRestoreArrayRead(p, &pv);
      VecRestoreArray(state, &x);
    }
    Vec local;
    DMGetLocalVector(dm, &local);
    DMGlobalToLocal(dm, state, INSERT_VALUES, local);
    const PetscScalar *xl;
    PetscScalar *x;
    VecGetArrayRead(local, &xl);
    VecGetArray(state, &x);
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
    VecRestoreArray(state, &x);
    VecRestoreArrayRead(local, &xl);
    DMRestoreLocalVector(dm, &local);
  }
  VecRestoreArrayRead(mediumLocal, &med);
  VecDestroy(&p);
  VecDestroy(&s);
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
  VecGetArrayWrite(p, &pv);
  PetscInt row = 0;
  for (PetscInt k = st[2]; k < st[2] + cnt[2]; ++k)
    for (PetscInt j = st[1]; j < st[1] + cnt[1]; ++j)
      for (PetscInt i = st[0]; i < st[0] + cnt[0]; ++i) pv[row++] = P[i];
  VecRestoreArrayWrite(p, &pv);
}

} // namespace fvm
