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

/// An allocator whose blocks of 1 MiB and more are whole huge pages: aligned
/// to 2 MiB, a multiple of 2 MiB long and advised for transparent huge pages,
/// so that filling them costs one page fault per 2 MiB instead of one per
/// 4 KiB (on virtual machines a fault costs about 5 µs: 10 MB of fresh
/// buffers cost 12 ms in faults, several times the work done in them). The
/// blocks come from the host's aligned operator new and are advised here, so
/// the library does not count on that operator new to advise them; the
/// meshmrf executable's (cli/huge_page_new.cpp) gives blocks of 4 MiB and
/// more memory that earlier large blocks freed, already paged in. Smaller
/// blocks, and every block off Linux, come from std::allocator.
template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  static constexpr std::size_t huge = std::size_t{2} << 20;
  static constexpr std::size_t whole_pages = std::size_t{1} << 20;

  T* allocate(std::size_t n) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const std::size_t bytes = n * sizeof(T);
    if (n <= (std::size_t(-1) >> 1) / sizeof(T) && bytes >= whole_pages) {
      const std::size_t length = rounded(bytes);
      void* p = ::operator new(length, std::align_val_t{huge});
      madvise(p, length, MADV_HUGEPAGE);  // advice: failure is harmless
      return static_cast<T*>(p);
    }
#endif
    return std::allocator<T>().allocate(n);
  }

  void deallocate(T* p, std::size_t n) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (n * sizeof(T) >= whole_pages) {
      ::operator delete(p, std::align_val_t{huge});
      return;
    }
#endif
    std::allocator<T>().deallocate(p, n);
  }

  // resize() and the sizing constructor default-initialise: elements of a
  // trivial type are left as the memory holds them (fresh pages, or a freed
  // block's contents), not zeroed, so that the first touch of a fresh page
  // happens where the buffer is first filled (on as many threads as fill it)
  // instead of in one pass of zeroes.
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

/// A vector of large buffers (HugePageAllocator), whose elements start
/// uninitialised: every one is written before it is read.
template <class T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace mrf::detail
