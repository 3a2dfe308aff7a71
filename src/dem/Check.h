#pragma once
// The return code of an MPI or PETSc call in src/dem goes to the project's one helper:
// a failure throws sys::PetscFailure naming the call, on the rank that saw it.
#include "sys/PetscError.h"

#define DEM_CHECK(call) ::sys::petscCheck((call), #call)
