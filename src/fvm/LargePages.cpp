#include "fvm/LargePages.h"
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <petscsys.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

// PETSc's default allocator (posix_memalign, free, realloc on this configuration):
// exported by libpetsc, declared only in its private sources.
extern "C" PetscErrorCode PetscMallocAlign(size_t, PetscBool, int, const char[], const char[], void **);
extern "C" PetscErrorCode PetscFreeAlign(void *, int, const char[], const char[]);
extern "C" PetscErrorCode PetscReallocAlign(size_t, int, const char[], const char[], void **);

namespace fvm {
namespace {
std::size_t alignedThreshold = kHugePage; // raised by useLargePagesForHeap

PetscErrorCode mallocLarge(size_t mem, PetscBool clear, int line, const char func[], const char file[], void **result) {
  if (mem >= alignedThreshold) {
    if ((*result = allocateHugeAligned(mem))) {
      if (clear) std::memset(*result, 0, mem);
      return 0;
    }
  }
  return PetscMallocAlign(mem, clear, line, func, file, result);
}
} // namespace

std::size_t hugeAlignedThreshold() { return alignedThreshold; }

void useLargePagesForPetsc() {
  // posix_memalign'd blocks are released by free(), as PetscFreeAlign does, so blocks
  // from before the switch and after it can be freed by either.
#if defined(PETSC_HAVE_POSIX_MEMALIGN) && !defined(PETSC_HAVE_MEMKIND)
  if (PetscTrMalloc == PetscMallocAlign && PetscTrFree == PetscFreeAlign)
    PetscMallocSet(mallocLarge, PetscFreeAlign, PetscReallocAlign);
#endif
}

void useLargePagesForHeap(MPI_Comm comm) {
  static bool called = false; // one reserve per process; the same answer on every rank
  if (called) return;
  called = true;
  MPI_Comm node;
  MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int ranksOnNode = 1;
  MPI_Comm_size(node, &ranksOnNode);
  MPI_Comm_free(&node);
#if defined(__GLIBC__)
  // Under strict overcommit accounting (mode 2) address space is charged as if used:
  // a reserve would take commit charge the run and its neighbours need.
  if (FILE *f = std::fopen("/proc/sys/vm/overcommit_memory", "r")) {
    int mode = 0;
    const bool strict = std::fscanf(f, "%d", &mode) == 1 && mode == 2;
    std::fclose(f);
    if (strict) return;
  }
  const long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || pageSize <= 0) return;
  const std::size_t share = std::size_t(pages) * std::size_t(pageSize) / 2 / std::size_t(ranksOnNode);
  const std::size_t reserve = std::min(share, std::size_t(8) << 30) / kHugePage * kHugePage;
  if (reserve < 32 * kHugePage) return;
  mallopt(M_TRIM_THRESHOLD, -1); // keep freed memory: it is already faulted in
  mallopt(M_MMAP_MAX, 0);        // for the one block below: from the heap, not a mapping of its own
  char *block = static_cast<char *>(std::malloc(reserve));
  mallopt(M_MMAP_MAX, 65536);    // glibc's default again: blocks of 32 MiB and more get their own mapping
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  if (!block) return;
  const std::uintptr_t lo = (reinterpret_cast<std::uintptr_t>(block) + kHugePage - 1) / kHugePage * kHugePage;
  const std::uintptr_t hi = (reinterpret_cast<std::uintptr_t>(block) + reserve) / kHugePage * kHugePage;
  madvise(reinterpret_cast<void *>(lo), hi - lo, MADV_HUGEPAGE); // advice only
  std::free(block); // back to the heap's top, where later allocations are carved from
  alignedThreshold = std::size_t(32) << 20;
#else
  (void)ranksOnNode;
#endif
}

} // namespace fvm
