#include "fvm/SchurUpperJacobi.h"

namespace fvm {

namespace {
constexpr PetscInt kPressure = 3; // unknowns are interleaved [u v w p] per cell
}

SchurUpperJacobi::SchurUpperJacobi(Mat A, BrinkmanSchur &schur) : A_(A), schur_(schur) {
  MatCreateVecs(A_, &invDiag_, &t_);
  PetscInt n;
  VecGetLocalSize(t_, &n);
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
  PetscFunctionReturn(0);
}

PetscErrorCode SchurUpperJacobi::apply(PC pc, Vec r, Vec y) {
  void *ctx;
  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &ctx));
  auto *self = static_cast<SchurUpperJacobi *>(ctx);
  PetscCall(copyPressure(r, self->rp_, Direction::ToPressure));
  PetscCall(self->schur_.applyInverse(self->rp_, self->yp_));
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
