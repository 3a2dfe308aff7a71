#pragma once
// Memory in transparent huge pages where the kernel allows it (THP "madvise" or
// "always"): first touch then costs one fault per 2 MiB instead of one per 4 KiB (on a
// VM a 4 KiB fault is expensive, docs/fluid.md, "Solver choices"); clearing fresh
// memory is the rest of the cost, so what is touched is kept packed. Elsewhere it is
// harmless: with THP off the advice is ignored.
// Two layers: the heap itself (useLargePagesForHeap), and big blocks 2 MiB aligned and
// advised on their own (allocateHugeAligned, above hugeAlignedThreshold()). Users of
// the second: LargePageVector for the assembler's arrays and the Brinkman Schur
// block's rows, and PETSc's own allocations through useLargePagesForPetsc().
#include <cstddef>
#include <cstdlib>
#include <mpi.h>
#include <new>
#include <sys/mman.h>
#include <vector>

namespace sys {

constexpr std::size_t kHugePage = std::size_t(2) << 20;

// A block of at least `bytes` (a multiple of 2 MiB), 2 MiB aligned, advised; null on failure.
inline void *allocateHugeAligned(std::size_t bytes) {
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void *p = nullptr;
  if (posix_memalign(&p, kHugePage, rounded) != 0) return nullptr;
  madvise(p, rounded, MADV_HUGEPAGE); // advice only: failure leaves ordinary pages
  return p;
}

// Route PETSc's large PetscMalloc()s through allocateHugeAligned (freed by PETSc's own
// free, which is free()). Call right after PetscInitialize; it does nothing when PETSc
// traces memory (-malloc_debug, -malloc_view, ...), so those keep working.
void useLargePagesForPetsc();

// Everything else (hypre's multigrid, PETSc's index sets and small work arrays, the
// code's own vectors) comes from glibc malloc's heap in 4 KiB pages, a first-touch fault
// each. This grows that heap once by a reserve of address
// space (half the node's physical memory over its ranks, at most 8 GiB; nothing is
// touched, so nothing becomes resident) and advises it MADV_HUGEPAGE, so what malloc
// carves from it later comes in 2 MiB pages. It also turns off trimming, so memory
// freed and allocated again is not faulted in again. Call right after PetscInitialize
// (collective on comm). Where the reserve cannot be had (a data-size limit, strict
// overcommit accounting, another malloc) it changes nothing; results never depend on it.
void useLargePagesForHeap(MPI_Comm comm);

// With useLargePagesForPetsc, useLargePagesForHeap also reserves as much address space
// again for PETSc's zeroed blocks of 64 KiB and more (PetscCalloc, every Vec's array):
// carved in order from memory never touched, they need no memset and are first touched
// where first used (LargePages.cpp, ZeroedZone). Whether it is there, and how much of
// it has been carved (a freed block is reused, cleared, before more is carved):
bool zeroedZoneReserved();
std::size_t zeroedZoneCarved();

// Smallest block given its own 2 MiB-aligned, advised allocation: 2 MiB, and 32 MiB
// once useLargePagesForHeap has advised the heap (below that, glibc then serves blocks
// from huge pages already, packed: no rounding up to 2 MiB, which touches memory no
// vector uses).
std::size_t hugeAlignedThreshold();

template <class T> struct LargePageAllocator {
  using value_type = T;
  LargePageAllocator() = default;
  template <class U> LargePageAllocator(const LargePageAllocator<U> &) {}
  // Both kinds of block are released by free(), so the threshold may change in between.
  T *allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    void *p = bytes < hugeAlignedThreshold() ? std::malloc(bytes ? bytes : 1) : allocateHugeAligned(bytes);
    if (!p) throw std::bad_alloc();
    return static_cast<T *>(p);
  }
  void deallocate(T *p, std::size_t) { std::free(p); }
  template <class U> bool operator==(const LargePageAllocator<U> &) const { return true; }
  template <class U> bool operator!=(const LargePageAllocator<U> &) const { return false; }
};

template <class T> using LargePageVector = std::vector<T, LargePageAllocator<T>>;

} // namespace sys
