#pragma once
// The flow solver's PetscLog events (-log_view), registered once after PetscInitialize.
#include <petscsys.h>

namespace fvm {

struct FlowEvents {
  PetscLogEvent assemble = 0, create = 0, schur = 0, darcy = 0;
};

// Registers them at the first call (collective then, like any PetscLogEventRegister).
PetscErrorCode flowEvents(const FlowEvents **events);

} // namespace fvm
