#include "sys/PetscShims.h"
// PetscObjectStateGet is declared only in this private header in PETSc 3.18 (public in
// later releases), and a PC type's methods and data live in the private struct _p_PC.
// Private headers may change between releases without notice, hence this one file: no
// other file of fibreperm includes a petsc/private header.
#include <petsc/private/pcimpl.h>
#include <petsc/private/petscimpl.h>

namespace sys {

PetscObjectState objectState(PetscObject obj) {
  PetscObjectState state = 0;
  PetscObjectStateGet(obj, &state);
  return state;
}

PetscErrorCode pcSetImplementation(PC pc, const PcMethods &m, void *data) {
  PetscFunctionBegin;
  pc->data = data;
  pc->ops->setup = m.setUp;
  pc->ops->apply = m.apply;
  pc->ops->setfromoptions = m.setFromOptions;
  pc->ops->view = m.view;
  pc->ops->destroy = m.destroy;
  PetscFunctionReturn(0);
}

PetscErrorCode pcData(PC pc, void **data) {
  PetscFunctionBegin;
  *data = pc->data;
  PetscFunctionReturn(0);
}

} // namespace sys
