#pragma once
// std::allocator for the assembler's big arrays (matrix values and columns, the
// stored Fixed part, term slots): blocks of 2 MiB or more are 2 MiB aligned and
// marked MADV_HUGEPAGE, so the kernel backs them with transparent huge pages where it
// can (THP "madvise" or "always"). First touch then costs one fault per 2 MiB instead
// of one per 4 KiB. On the benchmark VM a 4 KiB fault costs about 12 us (3 ms per MB
// touched); bench C's first assembly touches about 130 MB. Elsewhere it is harmless:
// with THP off the advice is ignored and the arrays are ordinary memory.
#include <cstddef>
#include <cstdlib>
#include <new>
#include <sys/mman.h>

namespace fvm {

template <class T> struct LargePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHugePage = std::size_t(2) << 20;
  LargePageAllocator() = default;
  template <class U> LargePageAllocator(const LargePageAllocator<U> &) {}
  T *allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePage) return static_cast<T *>(::operator new(bytes));
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void *p = nullptr;
    if (posix_memalign(&p, kHugePage, rounded) != 0) throw std::bad_alloc();
    madvise(p, rounded, MADV_HUGEPAGE); // advice only: failure leaves ordinary pages
    return static_cast<T *>(p);
  }
  void deallocate(T *p, std::size_t n) {
    if (n * sizeof(T) < kHugePage) ::operator delete(p);
    else std::free(p);
  }
  template <class U> bool operator==(const LargePageAllocator<U> &) const { return true; }
  template <class U> bool operator!=(const LargePageAllocator<U> &) const { return false; }
};

} // namespace fvm
