#include "sys/PetscShims.h"
// PetscObjectStateGet is declared only in this private header in PETSc 3.18 (public in
// later releases). Private headers may change between releases without
// notice, hence this one file: no other file of fibreperm includes a petsc/private
// header, and moving to a PETSc that declares it publicly only drops this include.
#include <petsc/private/petscimpl.h>

namespace sys {

PetscObjectState objectState(PetscObject obj) {
  PetscObjectState state = 0;
  PetscObjectStateGet(obj, &state);
  return state;
}

} // namespace sys
