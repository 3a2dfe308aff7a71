#include "sys/LargePages.h"
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <unordered_map>
#include <petscsys.h>
#include <sys/mman.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

// PETSc's default allocator (posix_memalign, free, realloc on this configuration):
// exported by libpetsc, declared only in its private sources.
extern "C" PetscErrorCode PetscMallocAlign(size_t, PetscBool, int, const char[], const char[], void **);
extern "C" PetscErrorCode PetscFreeAlign(void *, int, const char[], const char[]);
extern "C" PetscErrorCode PetscReallocAlign(size_t, int, const char[], const char[], void **);

namespace sys {
namespace {
std::size_t alignedThreshold = kHugePage; // raised by useLargePagesForHeap

// Address space for PETSc's zeroed blocks (PetscCalloc: every Vec's array among them).
// Blocks are carved in order from memory never touched, which the kernel hands out as
// zero pages, so they need no memset and are first touched where first used: a
// Krylov method's spare directions (GMRES allocates them ten at a time) never are, and
// the rest skip the memset that used to precede the kernel's own zeroing. Packed like
// the heap, so neighbours share huge pages. A freed block is kept and given, cleared,
// to a later request of at least half its size.
struct ZeroedZone {
  char *base = nullptr, *next = nullptr, *end = nullptr;
  std::unordered_map<const void *, std::size_t> live; // capacity of each block in use
  std::multimap<std::size_t, char *> spare;            // freed blocks by capacity
  bool holds(const void *p) const { return base && p >= base && p < end; }
};
ZeroedZone zone;
constexpr std::size_t kZoneMin = std::size_t(64) << 10; // smaller zeroed blocks: the heap

// Nothing is written into a fresh block (its capacity is kept aside): a header would
// touch the huge page it lies in.
void *zoneAllocate(std::size_t mem, bool clear) {
  const std::size_t need = (mem + 63) / 64 * 64; // 64-byte aligned blocks
  char *data = nullptr;
  std::size_t capacity = need;
  auto it = zone.spare.lower_bound(need);
  if (it != zone.spare.end() && it->first <= 2 * need) {
    data = it->second;
    capacity = it->first;
    zone.spare.erase(it);
    if (clear) std::memset(data, 0, mem); // touched before: no longer zero
  } else {
    if (std::size_t(zone.end - zone.next) < need) return nullptr;
    data = zone.next; // never touched: zero
    zone.next += need;
  }
  zone.live.emplace(data, capacity);
  return data;
}

PetscErrorCode mallocLarge(size_t mem, PetscBool clear, int line, const char func[], const char file[], void **result) {
  if (clear && mem >= kZoneMin && zone.base && (*result = zoneAllocate(mem, true))) return 0;
  if (mem >= alignedThreshold) {
    if ((*result = allocateHugeAligned(mem))) {
      if (clear) std::memset(*result, 0, mem);
      return 0;
    }
  }
  return PetscMallocAlign(mem, clear, line, func, file, result);
}

PetscErrorCode freeLarge(void *p, int line, const char func[], const char file[]) {
  if (zone.holds(p)) {
    auto it = zone.live.find(p);
    if (it == zone.live.end()) return PETSC_ERR_MEMC; // not a block of the zone's
    zone.spare.emplace(it->second, static_cast<char *>(p));
    zone.live.erase(it);
    return 0;
  }
  return PetscFreeAlign(p, line, func, file);
}

PetscErrorCode reallocLarge(size_t mem, int line, const char func[], const char file[], void **result) {
  if (!zone.holds(*result)) return PetscReallocAlign(mem, line, func, file, result);
  char *old = static_cast<char *>(*result);
  auto it = zone.live.find(old);
  if (it == zone.live.end()) return PETSC_ERR_MEMC;
  const std::size_t capacity = it->second;
  void *fresh = nullptr; // not zeroed: the heap
  PetscErrorCode ierr = mallocLarge(mem, PETSC_FALSE, line, func, file, &fresh);
  if (ierr || !fresh) return ierr ? ierr : PETSC_ERR_MEM;
  std::memcpy(fresh, old, std::min(mem, capacity));
  freeLarge(old, line, func, file);
  *result = fresh;
  return 0;
}

// Reserve the zone: address space only (nothing is touched, so nothing becomes resident).
void reserveZeroedZone(std::size_t bytes) {
  void *p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (p == MAP_FAILED) return;
  const std::uintptr_t lo = (reinterpret_cast<std::uintptr_t>(p) + kHugePage - 1) / kHugePage * kHugePage;
  madvise(reinterpret_cast<void *>(lo), bytes - (lo - reinterpret_cast<std::uintptr_t>(p)), MADV_HUGEPAGE);
  zone.base = static_cast<char *>(p);
  zone.next = reinterpret_cast<char *>(lo); // blocks from the first huge page boundary
  zone.end = zone.base + bytes;
}
} // namespace

std::size_t hugeAlignedThreshold() { return alignedThreshold; }

bool zeroedZoneReserved() { return zone.base != nullptr; }
std::size_t zeroedZoneCarved() { return zone.base ? std::size_t(zone.next - zone.base) : 0; }

void useLargePagesForPetsc() {
  // posix_memalign'd blocks are released by free(), as PetscFreeAlign does, so blocks
  // from before the switch and after it can be freed by either.
#if defined(PETSC_HAVE_POSIX_MEMALIGN) && !defined(PETSC_HAVE_MEMKIND)
  if (PetscTrMalloc == PetscMallocAlign && PetscTrFree == PetscFreeAlign)
    PetscMallocSet(mallocLarge, freeLarge, reallocLarge);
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
  // The zeroed zone, the same size as the heap's reserve, when PETSc's allocations go
  // through mallocLarge (useLargePagesForPetsc; not when PETSc traces memory).
  if (PetscTrMalloc == mallocLarge && !zone.base) reserveZeroedZone(reserve);
#else
  (void)ranksOnNode;
#endif
}

} // namespace sys
