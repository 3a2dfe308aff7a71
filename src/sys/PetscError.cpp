#include "sys/PetscError.h"
#include <string>

namespace sys {
namespace {
std::string describe(PetscErrorCode code, const char *where) {
  const char *text = nullptr;
  PetscErrorMessage(code, &text, nullptr); // the error class's text; null for an unknown code
  return std::string(where) + ": PETSc error " + std::to_string((int)code) + (text ? std::string(" (") + text + ")" : "") +
         " (message above)";
}
} // namespace

PetscFailure::PetscFailure(PetscErrorCode code, const char *where) : std::runtime_error(describe(code, where)), code_(code) {}

} // namespace sys
