// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Implementation detail (namespace mrf::detail, not part of the API):
// transparent huge pages for large fresh buffers.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace mrf::detail {

/// Asks the kernel to back [data, data + bytes) with transparent huge pages
/// before it is first written. A first write costs one page fault per 4 KiB
/// page otherwise: on virtual machines about 3 µs each, a quarter of building
/// a million-site graph. Only advice: no effect where THP is off or not Linux.
/// Only whole pages inside the buffer are advised, so neighbouring
/// allocations are untouched; a buffer of 2 to 4 MiB (a 4-byte array per site
/// of a million-site graph) still holds one aligned huge page, half its faults.
inline void advise_huge_pages(const void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::size_t huge = std::size_t{2} << 20, page = 4096;
  if (bytes < huge) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + page - 1) & ~(page - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(page - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data, (void)bytes;
#endif
}

/// reserve(n) then the advice, for a vector about to be filled.
template <class T, class A>
void reserve_huge(std::vector<T, A>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

/// An allocator whose blocks of 1 MiB and more are mappings of their own,
/// aligned to 2 MiB and advised for transparent huge pages, so that filling
/// them costs one page fault per 2 MiB instead of one per 4 KiB (on virtual
/// machines a fault costs about 5 µs: 10 MB of fresh buffers cost 12 ms in
/// faults, several times the work done in them). std::vector's own blocks
/// cannot get this: malloc aligns them to 16 bytes, and a same-sized block
/// freed and allocated again is mapped anew each time. Smaller blocks, and
/// every block off Linux, come from std::allocator.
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

  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }

 private:
  static std::size_t rounded(std::size_t bytes) { return (bytes + huge - 1) & ~(huge - 1); }
};

/// A vector of large fresh buffers (HugePageAllocator).
template <class T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

/// Allocator `Base` whose construction without arguments default-initialises:
/// resize(n) and vector(n) leave trivial elements unwritten. For buffers whose
/// every element a (parallel) pass writes before anything reads it: the
/// zero-fill std::vector does first is a serial pass over fresh memory, taking
/// all its page faults on the calling thread.
template <class T, class Base = std::allocator<T>>
struct DefaultInitAllocator : Base {
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U, typename std::allocator_traits<Base>::template rebind_alloc<U>>;
  };
  DefaultInitAllocator() = default;
  template <class U, class B>
  DefaultInitAllocator(const DefaultInitAllocator<U, B>& other) : Base(static_cast<const B&>(other)) {}
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// A vector whose elements start unwritten (DefaultInitAllocator) in
/// HugePageAllocator's blocks: every element is to be written before it is read.
template <class T>
using HugeBuffer = std::vector<T, DefaultInitAllocator<T, HugePageAllocator<T>>>;

}  // namespace mrf::detail
