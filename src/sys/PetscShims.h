#pragma once
// PETSc functions fibreperm needs that PETSc 3.18 declares only in a private header.
// Callers include this instead of <petsc/private/...>; PetscShims.cpp is the one file
// that includes the private header, so a PETSc upgrade changes that file alone.
#include <petscsys.h>

namespace sys {

// The object's state counter (PetscObjectStateGet), which PETSc increases when the
// object changes (a Vec's array written, a Mat assembled): an unchanged state means
// unchanged contents. Per process: a write on one rank bumps only that rank's counter.
PetscObjectState objectState(PetscObject obj);

} // namespace sys
