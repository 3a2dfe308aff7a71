#include "fvm/FlowPreconditioners.h"
#include "fvm/BrinkmanSchur.h"
#include "fvm/SchurUpperJacobi.h"
#include "sys/PetscShims.h"
#include <petscksp.h>

// The PC methods follow PETSc's own implementations (src/ksp/pc/impls/jacobi/jacobi.c):
// a create function for PCRegister installs them and the type's data, here one pointer
// to the fibreperm object that does the work. The private PC struct is reached only
// through sys::pcSetImplementation and sys::pcData (PetscShims.cpp).
namespace fvm {
namespace {

struct Data {
  BrinkmanSchur *schur = nullptr;
  SchurUpperJacobi *upper = nullptr;
};

PetscErrorCode dataOf(PC pc, Data **d) {
  void *v = nullptr;
  PetscFunctionBeginUser;
  PetscCall(sys::pcData(pc, &v));
  *d = static_cast<Data *>(v);
  PetscFunctionReturn(0);
}

// The type's operator, or an error naming what is missing (a PC type chosen by option
// alone, without the flow solver that owns its operator).
template <class T> PetscErrorCode operatorOf(PC pc, T *Data::*member, T **op) {
  Data *d = nullptr;
  PetscFunctionBeginUser;
  PetscCall(dataOf(pc, &d));
  PetscCheck(d && d->*member, PetscObjectComm((PetscObject)pc), PETSC_ERR_ARG_WRONGSTATE,
             "this PC applies an operator of fibreperm's flow solver; it cannot be chosen by option alone");
  *op = d->*member;
  PetscFunctionReturn(0);
}

PetscErrorCode destroyData(PC pc) {
  Data *d = nullptr;
  PetscFunctionBeginUser;
  PetscCall(dataOf(pc, &d));
  delete d;
  PetscFunctionReturn(0);
}

// The Brinkman Schur block and its inner solve, at the viewer's indentation.
PetscErrorCode viewSchur(const BrinkmanSchur &schur, PetscViewer viewer) {
  PetscFunctionBeginUser;
  PetscCall(PetscViewerASCIIPrintf(viewer, "Brinkman (Cahouet-Chabard) Schur block: S^-1 ~ -(mu/n I + L^-1), "
                                           "L = -div(n^2/(beta' + eps) grad)\n"));
  PetscCall(PetscViewerASCIIPrintf(viewer, "  Oseen reaction in L: %s (largest share of a face coefficient %g)\n",
                                   schur.oseenKept() ? "kept" : "left out", schur.oseenShare()));
  PetscCall(PetscViewerASCIIPrintf(viewer, "  inner solve of L (options prefix -pressure_):\n"));
  PetscCall(PetscViewerASCIIPushTab(viewer));
  PetscCall(KSPView(schur.inner(), viewer));
  PetscCall(PetscViewerASCIIPopTab(viewer));
  PetscFunctionReturn(0);
}

PetscErrorCode applyBrinkman(PC pc, Vec r, Vec z) {
  BrinkmanSchur *schur = nullptr;
  PetscFunctionBeginUser;
  PetscCall(operatorOf(pc, &Data::schur, &schur));
  PetscCall(schur->applyInverse(r, z));
  PetscFunctionReturn(0);
}

PetscErrorCode viewBrinkman(PC pc, PetscViewer viewer) {
  Data *d = nullptr;
  PetscBool ascii;
  PetscFunctionBeginUser;
  PetscCall(dataOf(pc, &d));
  PetscCall(PetscObjectTypeCompare((PetscObject)viewer, PETSCVIEWERASCII, &ascii));
  if (ascii && d->schur) PetscCall(viewSchur(*d->schur, viewer));
  PetscFunctionReturn(0);
}

PetscErrorCode createBrinkman(PC pc) {
  PetscFunctionBeginUser;
  sys::PcMethods m;
  m.apply = applyBrinkman;
  m.view = viewBrinkman;
  m.destroy = destroyData;
  PetscCall(sys::pcSetImplementation(pc, m, new Data));
  PetscFunctionReturn(0);
}

PetscErrorCode setUpUpper(PC pc) {
  SchurUpperJacobi *op = nullptr;
  PetscFunctionBeginUser;
  PetscCall(operatorOf(pc, &Data::upper, &op));
  PetscCall(op->setUp());
  PetscFunctionReturn(0);
}

PetscErrorCode applyUpper(PC pc, Vec r, Vec y) {
  SchurUpperJacobi *op = nullptr;
  PetscFunctionBeginUser;
  PetscCall(operatorOf(pc, &Data::upper, &op));
  PetscCall(op->apply(r, y));
  PetscFunctionReturn(0);
}

PetscErrorCode viewUpper(PC pc, PetscViewer viewer) {
  Data *d = nullptr;
  PetscBool ascii;
  PetscFunctionBeginUser;
  PetscCall(dataOf(pc, &d));
  PetscCall(PetscObjectTypeCompare((PetscObject)viewer, PETSCVIEWERASCII, &ascii));
  if (!ascii || !d->upper) PetscFunctionReturn(0);
  PetscCall(PetscViewerASCIIPrintf(viewer, "Schur upper factorisation applied directly (no sub-matrices): "
                                           "y_p = S^-1 r_p, y_u = D^-1 (r_u - B^T y_p), D the velocity diagonal\n"));
  PetscCall(viewSchur(d->upper->schur(), viewer));
  PetscFunctionReturn(0);
}

PetscErrorCode createUpper(PC pc) {
  PetscFunctionBeginUser;
  sys::PcMethods m;
  m.setUp = setUpUpper;
  m.apply = applyUpper;
  m.view = viewUpper;
  m.destroy = destroyData;
  PetscCall(sys::pcSetImplementation(pc, m, new Data));
  PetscFunctionReturn(0);
}

// Sets the operator of a PC already of type `type`.
template <class T> PetscErrorCode setOperator(PC pc, const char *type, T *Data::*member, T *op) {
  PetscBool is;
  Data *d = nullptr;
  PetscFunctionBeginUser;
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, type, &is));
  PetscCheck(is, PetscObjectComm((PetscObject)pc), PETSC_ERR_ARG_WRONG, "the PC is not of type %s", type);
  PetscCall(dataOf(pc, &d));
  d->*member = op;
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode registerFlowPreconditioners() {
  PetscFunctionBeginUser;
  PetscCall(PCRegister(PCBRINKMANSCHUR, createBrinkman));
  PetscCall(PCRegister(PCSCHURUPPERJACOBI, createUpper));
  PetscFunctionReturn(0);
}

PetscErrorCode PCBrinkmanSchurSetOperator(PC pc, BrinkmanSchur *schur) {
  return setOperator(pc, PCBRINKMANSCHUR, &Data::schur, schur);
}

PetscErrorCode PCSchurUpperJacobiSetOperator(PC pc, SchurUpperJacobi *op) {
  return setOperator(pc, PCSCHURUPPERJACOBI, &Data::upper, op);
}

} // namespace fvm
