#include "fvm/LargePages.h"
#include <cstring>
#include <petscsys.h>

// PETSc's default allocator (posix_memalign, free, realloc on this configuration):
// exported by libpetsc, declared only in its private sources.
extern "C" PetscErrorCode PetscMallocAlign(size_t, PetscBool, int, const char[], const char[], void **);
extern "C" PetscErrorCode PetscFreeAlign(void *, int, const char[], const char[]);
extern "C" PetscErrorCode PetscReallocAlign(size_t, int, const char[], const char[], void **);

namespace fvm {
namespace {
PetscErrorCode mallocLarge(size_t mem, PetscBool clear, int line, const char func[], const char file[], void **result) {
  if (mem >= kHugePage) {
    if ((*result = allocateHugeAligned(mem))) {
      if (clear) std::memset(*result, 0, mem);
      return 0;
    }
  }
  return PetscMallocAlign(mem, clear, line, func, file, result);
}
} // namespace

void useLargePagesForPetsc() {
  // posix_memalign'd blocks are released by free(), as PetscFreeAlign does, so blocks
  // from before the switch and after it can be freed by either.
#if defined(PETSC_HAVE_POSIX_MEMALIGN) && !defined(PETSC_HAVE_MEMKIND)
  if (PetscTrMalloc == PetscMallocAlign && PetscTrFree == PetscFreeAlign)
    PetscMallocSet(mallocLarge, PetscFreeAlign, PetscReallocAlign);
#endif
}

} // namespace fvm
