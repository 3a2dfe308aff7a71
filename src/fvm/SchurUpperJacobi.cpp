#include "fvm/SchurUpperJacobi.h"

namespace fvm {

namespace {
constexpr PetscInt kPressure = 3; // unknowns are interleaved [u v w p] per cell
}

SchurUpperJacobi::SchurUpperJacobi(Mat A, BrinkmanSchur &schur) : A_(A), schur_(schur) {
  PetscBool seq;
  PetscObjectTypeCompare((PetscObject)A_, MATSEQAIJ, &seq);
  seq_ = seq;
  MatCreateVecs(A_, &invDiag_, seq_ ? nullptr : &t_);
  PetscInt n;
  VecGetLocalSize(invDiag_, &n);
  MPI_Comm comm;
  PetscObjectGetComm((PetscObject)A_, &comm);
  VecCreateMPI(comm, n / 4, PETSC_DETERMINE, &rp_);
  VecDuplicate(rp_, &yp_);
}

SchurUpperJacobi::~SchurUpperJacobi() {
  VecDestroy(&invDiag_);
  VecDestroy(&t_);
  VecDestroy(&rp_);
  VecDestroy(&yp_);
}

void SchurUpperJacobi::attach(PC pc) {
  PCSetType(pc, PCSHELL);
  PCShellSetContext(pc, this);
  PCShellSetSetUp(pc, setUp);
  PCShellSetApply(pc, apply);
  PCShellSetName(pc, "Schur upper factorisation, velocity block point Jacobi, Schur block Brinkman "
                     "(no sub-matrices); inner solve -pressure_");
}

// Strided copy between the saddle-point layout and the pressure unknowns, either way
// (the KSP's work vectors carry no block size, so VecStrideGather/Scatter do not apply).
enum class Direction { ToPressure, ToFull };
static PetscErrorCode copyPressure(Vec from, Vec to, Direction dir) {
  const PetscScalar *src;
  PetscScalar *dst;
  PetscInt n;
  PetscFunctionBeginUser;
  PetscCall(VecGetLocalSize(dir == Direction::ToPressure ? to : from, &n));
  PetscCall(VecGetArrayRead(from, &src)); // PCApply's input is read-locked
  PetscCall(VecGetArray(to, &dst));
  for (PetscInt i = 0; i < n; ++i) {
    if (dir == Direction::ToPressure) dst[i] = src[4 * i + kPressure];
    else dst[4 * i + kPressure] = src[i];
  }
  PetscCall(VecRestoreArray(to, &dst));
  PetscCall(VecRestoreArrayRead(from, &src));
  PetscFunctionReturn(0);
}

PetscErrorCode SchurUpperJacobi::setUp(PC pc) {
  void *ctx;
  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &ctx));
  auto *self = static_cast<SchurUpperJacobi *>(ctx);
  PetscCall(MatGetDiagonal(self->A_, self->invDiag_));
  PetscScalar *d;
  PetscInt n;
  PetscCall(VecGetLocalSize(self->invDiag_, &n));
  PetscCall(VecGetArray(self->invDiag_, &d));
  for (PetscInt i = 0; i < n; ++i) d[i] = i % 4 == kPressure ? 0.0 : 1.0 / d[i]; // continuity rows: zero diagonal
  PetscCall(VecRestoreArray(self->invDiag_, &d));
  if (self->seq_) { // the pressure entries of each velocity row (the pattern is fixed)
    const PetscInt *ia, *ja;
    PetscInt nrows;
    PetscBool done;
    PetscCall(MatGetRowIJ(self->A_, 0, PETSC_FALSE, PETSC_FALSE, &nrows, &ia, &ja, &done));
    PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_SUP, "SchurUpperJacobi: no row structure");
    self->pStart_.assign(1, 0);
    self->pEntry_.clear();
    self->pCell_.clear();
    for (PetscInt i = 0; i < nrows; ++i) {
      if (i % 4 != kPressure)
        for (PetscInt e = ia[i]; e < ia[i + 1]; ++e)
          if (ja[e] % 4 == kPressure) {
            self->pEntry_.push_back(e);
            self->pCell_.push_back(ja[e] / 4);
          }
      self->pStart_.push_back((PetscInt)self->pEntry_.size());
    }
    PetscCall(MatRestoreRowIJ(self->A_, 0, PETSC_FALSE, PETSC_FALSE, &nrows, &ia, &ja, &done));
  }
  PetscFunctionReturn(0);
}

// y_u = D^-1 (r_u - B^T y_p) and y_p in one pass: B^T y_p from the pressure entries of
// the velocity rows (the same products, in the same order, as A [0; y_p]).
PetscErrorCode SchurUpperJacobi::applyVelocityFused(Vec r, Vec y) {
  const PetscScalar *rv, *dv, *pv, *a;
  PetscScalar *yv;
  PetscInt n;
  PetscFunctionBeginUser;
  PetscCall(VecGetLocalSize(y, &n));
  PetscCall(VecGetArrayRead(r, &rv));
  PetscCall(VecGetArrayRead(invDiag_, &dv));
  PetscCall(VecGetArrayRead(yp_, &pv));
  PetscCall(MatSeqAIJGetArrayRead(A_, &a));
  PetscCall(VecGetArrayWrite(y, &yv));
  for (PetscInt i = 0; i < n; ++i) {
    if (i % 4 == kPressure) {
      yv[i] = pv[i / 4];
      continue;
    }
    PetscScalar bt = 0.0;
    for (PetscInt e = pStart_[i]; e < pStart_[i + 1]; ++e) bt += a[pEntry_[e]] * pv[pCell_[e]];
    yv[i] = dv[i] * (rv[i] + -1.0 * bt);
  }
  PetscCall(VecRestoreArrayWrite(y, &yv));
  PetscCall(MatSeqAIJRestoreArrayRead(A_, &a));
  PetscCall(VecRestoreArrayRead(yp_, &pv));
  PetscCall(VecRestoreArrayRead(invDiag_, &dv));
  PetscCall(VecRestoreArrayRead(r, &rv));
  PetscFunctionReturn(0);
}

PetscErrorCode SchurUpperJacobi::apply(PC pc, Vec r, Vec y) {
  void *ctx;
  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &ctx));
  auto *self = static_cast<SchurUpperJacobi *>(ctx);
  PetscCall(copyPressure(r, self->rp_, Direction::ToPressure));
  PetscCall(self->schur_.applyInverse(self->rp_, self->yp_));
  if (self->seq_) {
    PetscCall(self->applyVelocityFused(r, y));
    PetscFunctionReturn(0);
  }
  // y = [0; y_p] is the MatMult input (no extra vector): the velocity rows of A y are B^T y_p.
  PetscCall(VecSet(y, 0.0));
  PetscCall(copyPressure(self->yp_, y, Direction::ToFull));
  PetscCall(MatMult(self->A_, y, self->t_));
  PetscCall(VecAYPX(self->t_, -1.0, r));                   // r - A y
  PetscCall(VecPointwiseMult(y, self->invDiag_, self->t_)); // y_u = D^-1 (r_u - B^T y_p), y_p = 0
  PetscCall(copyPressure(self->yp_, y, Direction::ToFull));
  PetscFunctionReturn(0);
}

} // namespace fvm
