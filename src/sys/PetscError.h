#pragma once
// One way from a PETSc error code to a C++ exception, for the module boundaries: code
// inside a module checks every PETSc call with PetscCall in functions returning
// PetscErrorCode, and the public function that C++ callers see passes that code to
// sys::petscCheck, which throws sys::PetscFailure on a non-zero code.
#include <petscsys.h>
#include <stdexcept>

namespace sys {

// A PETSc call failed; PETSc printed its own message and traceback already.
class PetscFailure : public std::runtime_error {
public:
  PetscFailure(PetscErrorCode code, const char *where);
  PetscErrorCode code() const { return code_; }

private:
  PetscErrorCode code_;
};

// Throws PetscFailure naming where (e.g. "fvm::FlowSolver::prepare") if code is non-zero.
inline void petscCheck(PetscErrorCode code, const char *where) {
  if (code) throw PetscFailure(code, where);
}

} // namespace sys
