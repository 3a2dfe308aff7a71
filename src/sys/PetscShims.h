#pragma once
// PETSc functions fibreperm needs that PETSc 3.18 declares only in a private header.
// Callers include this instead of <petsc/private/...>; PetscShims.cpp is the one file
// that includes the private headers, so a PETSc upgrade changes that file alone.
#include <petscpc.h>

namespace sys {

// The object's state counter (PetscObjectStateGet), which PETSc increases when the
// object changes (a Vec's array written, a Mat assembled): an unchanged state means
// unchanged contents. Per process: a write on one rank bumps only that rank's counter.
PetscObjectState objectState(PetscObject obj);

// The methods of a preconditioner type registered with PCRegister (null: PETSc's
// default for that step), as PETSc's own implementations fill them in
// (src/ksp/pc/impls/jacobi/jacobi.c).
struct PcMethods {
  PetscErrorCode (*setUp)(PC) = nullptr;
  PetscErrorCode (*apply)(PC, Vec, Vec) = nullptr;
  PetscErrorCode (*setFromOptions)(PC, PetscOptionItems *) = nullptr;
  PetscErrorCode (*view)(PC, PetscViewer) = nullptr;
  PetscErrorCode (*destroy)(PC) = nullptr;
};

// For a PC type's create function (the one given to PCRegister): install the methods
// and the type's data. A PC implementation writes the private struct _p_PC, so this is
// where fibreperm's PC types reach it.
PetscErrorCode pcSetImplementation(PC pc, const PcMethods &methods, void *data);
// The data the type's create function installed (null before PCSetType).
PetscErrorCode pcData(PC pc, void **data);

} // namespace sys
