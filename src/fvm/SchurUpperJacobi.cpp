#include "fvm/SchurUpperJacobi.h"
#include "fvm/FlowPreconditioners.h"
#include "fvm/Slots.h"
#include "sys/PetscError.h"

namespace fvm {

namespace {
PetscErrorCode createWork(Mat A, Vec *invDiag, Vec *rp, Vec *yp) {
  PetscInt n;
  MPI_Comm comm;
  PetscFunctionBeginUser;
  PetscCall(MatCreateVecs(A, invDiag, nullptr));
  PetscCall(VecGetLocalSize(*invDiag, &n));
  PetscCall(PetscObjectGetComm((PetscObject)A, &comm));
  PetscCall(VecCreateMPI(comm, cellOf(n), PETSC_DETERMINE, rp));
  PetscCall(VecDuplicate(*rp, yp));
  PetscFunctionReturn(0);
}
} // namespace

SchurUpperJacobi::SchurUpperJacobi(Mat A, BrinkmanSchur &schur) : A_(A), schur_(schur) {
  const PetscErrorCode ierr = createWork(A_, &invDiag_, &rp_, &yp_);
  if (ierr) release(); // a constructor that throws runs no destructor
  sys::petscCheck(ierr, "fvm::SchurUpperJacobi");
}

SchurUpperJacobi::~SchurUpperJacobi() { release(); }

void SchurUpperJacobi::release() {
  VecDestroy(&invDiag_);
  VecDestroy(&rp_);
  VecDestroy(&yp_);
  VecDestroy(&ghostP_);
  VecScatterDestroy(&toGhost_);
}

PetscErrorCode SchurUpperJacobi::attach(PC pc) {
  PetscFunctionBeginUser;
  PetscCall(PCSetType(pc, PCSCHURUPPERJACOBI));
  PetscCall(PCSchurUpperJacobiSetOperator(pc, this));
  PetscFunctionReturn(0);
}

// The pressure unknowns of a saddle-point vector (the KSP's work vectors carry no block
// size, so VecStrideGather does not apply). The way back is fused into applyVelocity.
static PetscErrorCode gatherPressure(Vec from, Vec to) {
  const PetscScalar *src;
  PetscScalar *dst;
  PetscInt n;
  PetscFunctionBeginUser;
  PetscCall(VecGetLocalSize(to, &n));
  PetscCall(VecGetArrayRead(from, &src)); // PCApply's input is read-locked
  PetscCall(VecGetArrayWrite(to, &dst));
  for (PetscInt i = 0; i < n; ++i) dst[i] = src[slotIndex(i, kSlotP)];
  PetscCall(VecRestoreArrayWrite(to, &dst));
  PetscCall(VecRestoreArrayRead(from, &src));
  PetscFunctionReturn(0);
}

PetscErrorCode SchurUpperJacobi::setUp() {
  PetscScalar *d;
  PetscInt n;
  PetscFunctionBeginUser;
  PetscCall(MatGetDiagonal(A_, invDiag_));
  PetscCall(VecGetLocalSize(invDiag_, &n));
  PetscCall(VecGetArray(invDiag_, &d));
  for (PetscInt i = 0; i < n; ++i) d[i] = isPressure(i) ? 0.0 : 1.0 / d[i]; // continuity rows: zero diagonal
  PetscCall(VecRestoreArray(invDiag_, &d));
  PetscCall(findPressureEntries());
  PetscFunctionReturn(0);
}

// The pressure entries of each velocity row, in the owned block (columns of this rank's
// cells) and, on several ranks, in the off-rank block (ghost pressures, gathered from
// y_p by toGhost_). The pattern is fixed, so this is redone only with the preconditioner.
PetscErrorCode SchurUpperJacobi::findPressureEntries() {
  PetscFunctionBeginUser;
  PetscBool mpi;
  PetscCall(PetscObjectTypeCompare((PetscObject)A_, MATMPIAIJ, &mpi));
  Mat blocks[2] = {A_, nullptr};
  const PetscInt *garray = nullptr;
  if (mpi) PetscCall(MatMPIAIJGetSeqAIJ(A_, &blocks[0], &blocks[1], &garray));
  std::vector<PetscInt> ghostGlobal; // global pressure index of each ghost, in Ao's column order
  for (int b = 0; b < 2; ++b) {
    Entries &E = entries_[b];
    E.start.assign(1, 0);
    E.cell.clear();
    E.coef.clear();
    if (!blocks[b]) continue;
    const PetscInt *ia, *ja;
    PetscInt nrows;
    PetscBool done;
    PetscCall(MatGetRowIJ(blocks[b], 0, PETSC_FALSE, PETSC_FALSE, &nrows, &ia, &ja, &done));
    PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_SUP, "SchurUpperJacobi: no row structure");
    const PetscScalar *a;
    PetscCall(MatSeqAIJGetArrayRead(blocks[b], &a));
    std::vector<PetscInt> ghostOf; // Ao column -> ghost slot (-1: not a pressure column)
    if (b == 1) {
      PetscInt ncols;
      PetscCall(MatGetLocalSize(blocks[1], nullptr, &ncols));
      ghostOf.assign(ncols, -1);
      for (PetscInt c = 0; c < ncols; ++c)
        if (isPressure(garray[c])) {
          ghostOf[c] = (PetscInt)ghostGlobal.size();
          ghostGlobal.push_back(cellOf(garray[c]));
        }
    }
    // Counted first, so the arrays are allocated once at their size (growing them by
    // doubling touches and copies twice the memory).
    PetscInt count = 0;
    for (PetscInt i = 0; i < nrows; ++i)
      if (!isPressure(i))
        for (PetscInt e = ia[i]; e < ia[i + 1]; ++e) count += b == 0 ? isPressure(ja[e]) : ghostOf[ja[e]] >= 0;
    E.start.reserve(nrows + 1);
    E.cell.reserve(count);
    E.coef.reserve(count);
    // Owned block: local columns, and a rank's range starts at a cell, so slotOf(column) is the component.
    for (PetscInt i = 0; i < nrows; ++i) {
      if (!isPressure(i))
        for (PetscInt e = ia[i]; e < ia[i + 1]; ++e) {
          const PetscInt slot = b == 0 ? (isPressure(ja[e]) ? cellOf(ja[e]) : -1) : ghostOf[ja[e]];
          if (slot < 0) continue;
          E.coef.push_back(a[e]);
          E.cell.push_back(slot);
        }
      E.start.push_back((PetscInt)E.cell.size());
    }
    PetscCall(MatSeqAIJRestoreArrayRead(blocks[b], &a));
    PetscCall(MatRestoreRowIJ(blocks[b], 0, PETSC_FALSE, PETSC_FALSE, &nrows, &ia, &ja, &done));
  }
  PetscCall(VecDestroy(&ghostP_));
  PetscCall(VecScatterDestroy(&toGhost_));
  if (mpi) {
    IS from;
    PetscCall(ISCreateGeneral(PETSC_COMM_SELF, (PetscInt)ghostGlobal.size(), ghostGlobal.data(), PETSC_COPY_VALUES, &from));
    PetscCall(VecCreateSeq(PETSC_COMM_SELF, (PetscInt)ghostGlobal.size(), &ghostP_));
    PetscCall(VecScatterCreate(yp_, from, ghostP_, nullptr, &toGhost_));
    PetscCall(ISDestroy(&from));
  }
  PetscFunctionReturn(0);
}

// y_u = D^-1 (r_u - B^T y_p) and y_p in one pass: B^T y_p from the pressure entries of
// the velocity rows, owned block first and then the off-rank one (the same products in
// the same order as MatMult's A [0; y_p], so the result is the field split's).
PetscErrorCode SchurUpperJacobi::applyVelocity(Vec r, Vec y) {
  const PetscScalar *rv, *dv, *pv[2] = {nullptr, nullptr};
  PetscScalar *yv;
  PetscInt n;
  PetscFunctionBeginUser;
  if (toGhost_) {
    PetscCall(VecScatterBegin(toGhost_, yp_, ghostP_, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecScatterEnd(toGhost_, yp_, ghostP_, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecGetArrayRead(ghostP_, &pv[1]));
  }
  PetscCall(VecGetLocalSize(y, &n));
  PetscCall(VecGetArrayRead(r, &rv));
  PetscCall(VecGetArrayRead(invDiag_, &dv));
  PetscCall(VecGetArrayRead(yp_, &pv[0]));
  PetscCall(VecGetArrayWrite(y, &yv));
  const int nb = toGhost_ ? 2 : 1;
  for (PetscInt i = 0; i < n; ++i) {
    if (isPressure(i)) {
      yv[i] = pv[0][cellOf(i)];
      continue;
    }
    PetscScalar bt = 0.0;
    for (int b = 0; b < nb; ++b) {
      const Entries &E = entries_[b];
      for (PetscInt e = E.start[i]; e < E.start[i + 1]; ++e) bt += E.coef[e] * pv[b][E.cell[e]];
    }
    yv[i] = dv[i] * (rv[i] + -1.0 * bt);
  }
  PetscCall(VecRestoreArrayWrite(y, &yv));
  PetscCall(VecRestoreArrayRead(yp_, &pv[0]));
  PetscCall(VecRestoreArrayRead(invDiag_, &dv));
  PetscCall(VecRestoreArrayRead(r, &rv));
  if (toGhost_) PetscCall(VecRestoreArrayRead(ghostP_, &pv[1]));
  PetscFunctionReturn(0);
}

PetscErrorCode SchurUpperJacobi::apply(Vec r, Vec y) {
  PetscFunctionBeginUser;
  PetscCall(gatherPressure(r, rp_));
  PetscCall(schur_.applyInverse(rp_, yp_));
  PetscCall(applyVelocity(r, y));
  PetscFunctionReturn(0);
}

} // namespace fvm
