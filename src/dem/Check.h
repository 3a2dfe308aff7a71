#pragma once
// The return code of an MPI or PETSc call in src/dem: a failure throws
// std::runtime_error naming the call, on the rank that saw it.
#include <stdexcept>
#include <string>

namespace dem {

inline void checkCall(int code, const char *call) {
  if (code) throw std::runtime_error(std::string("DEM: ") + call + " failed with error " + std::to_string(code));
}

} // namespace dem

#define DEM_CHECK(call) ::dem::checkCall((call), #call)
