// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Implementation detail, not installed: transparent huge pages for the flow
// network's edge arrays. A million-vertex `meshmrf label -k 2` runs 15-20 %
// faster with them (its minimum cut fills some 240 MB of fresh edge
// arrays; one page fault per 4 KiB costs more than the cut).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace mrf::detail {

/// An allocator whose blocks of 1 MiB and more are mappings of their own,
/// aligned to 2 MiB and advised for transparent huge pages, so that filling
/// them costs one page fault per 2 MiB instead of one per 4 KiB (on virtual
/// machines a fault costs about 5 µs: 10 MB of fresh buffers cost 12 ms in
/// faults, several times the work done in them). The library cannot count on
/// its host's operator new for this (the meshmrf executable's advises the
/// blocks malloc returns, cli/huge_page_new.cpp; a program embedding the
/// library has its own), so these buffers take mappings of their own, whole
/// huge pages from the first byte. Smaller blocks, and every block off Linux,
/// come from std::allocator.
template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  static constexpr std::size_t huge = std::size_t{2} << 20;
  static constexpr std::size_t own_mapping = std::size_t{1} << 20;

  T* allocate(std::size_t n) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const std::size_t bytes = n * sizeof(T);
    if (n <= (std::size_t(-1) >> 1) / sizeof(T) && bytes >= own_mapping) {
      const std::size_t length = rounded(bytes);
      // Over-map by one huge page, then unmap the slack on both sides.
      void* p = mmap(nullptr, length + huge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (p == MAP_FAILED) throw std::bad_alloc();
      const auto start = reinterpret_cast<std::uintptr_t>(p);
      const auto aligned = (start + huge - 1) & ~(huge - 1);
      if (aligned > start) munmap(p, aligned - start);
      if (start + huge > aligned) munmap(reinterpret_cast<void*>(aligned + length), start + huge - aligned);
      madvise(reinterpret_cast<void*>(aligned), length, MADV_HUGEPAGE);
      return reinterpret_cast<T*>(aligned);
    }
#endif
    return std::allocator<T>().allocate(n);
  }

  void deallocate(T* p, std::size_t n) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (n * sizeof(T) >= own_mapping) {
      munmap(p, rounded(n * sizeof(T)));
      return;
    }
#endif
    std::allocator<T>().deallocate(p, n);
  }

  // resize() and the sizing constructor default-initialise: elements of a
  // trivial type are left as the mapping gives them, not zeroed, so that the
  // first touch of each page happens where the buffer is first filled (on
  // as many threads as fill it) instead of in one pass of zeroes.
  template <class U>
  void construct(U* p) noexcept(noexcept(U())) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }

 private:
  static std::size_t rounded(std::size_t bytes) { return (bytes + huge - 1) & ~(huge - 1); }
};

/// A vector of large fresh buffers (HugePageAllocator), whose elements start
/// uninitialised: every one is written before it is read.
template <class T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace mrf::detail
