// SPDX-License-Identifier: GPL-3.0-or-later
// The executable's global operator new: a block of 4 MiB or more is advised
// for transparent huge pages (madvise MADV_HUGEPAGE) before anything touches
// it, so that filling it costs one page fault per 2 MiB instead of one per
// 4 KiB. On a virtual machine a fault costs several microseconds, and a
// million-vertex command fills about a gigabyte of fresh buffers (the mesh's
// property arrays, the file's text, the site graph): `meshmrf label` on
// 1.7 million vertices spends about a quarter of its time in page faults
// without this. The blocks come from malloc as with the default operator new,
// so the default operator delete (free) releases them; where the kernel runs
// huge pages always or never, or off Linux, the advice changes nothing.
// Under AddressSanitizer the sanitizer's own operator new stays, so that it
// keeps checking that blocks are freed as they were allocated.
// This file belongs to the executable only: a program that embeds the
// library chooses its own allocation policy (with glibc, the environment
// variable GLIBC_TUNABLES=glibc.malloc.hugetlb=1 has the same effect).

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define MESHMRF_KEEP_OPERATOR_NEW 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MESHMRF_KEEP_OPERATOR_NEW 1
#endif
#endif

#if !defined(MESHMRF_KEEP_OPERATOR_NEW)

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace {

constexpr std::size_t advised = std::size_t{4} << 20;

void advise_huge_pages([[maybe_unused]] void* block, [[maybe_unused]] std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  static const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto begin = reinterpret_cast<std::uintptr_t>(block) & ~(page - 1);
  const auto end = reinterpret_cast<std::uintptr_t>(block) + bytes;
  madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice: failure is harmless
#endif
}

// Blocks from `allocate` (malloc or aligned_alloc, as libstdc++'s defaults,
// whose operator delete frees them), the new handler called in between
// failures as the standard asks.
template <class Allocate>
void* allocate_advised(std::size_t bytes, Allocate allocate) {
  for (;;) {
    if (void* block = allocate(bytes == 0 ? 1 : bytes)) {
      if (bytes >= advised) advise_huge_pages(block, bytes);
      return block;
    }
    const std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

}  // namespace

void* operator new(std::size_t bytes) { return allocate_advised(bytes, [](std::size_t n) { return std::malloc(n); }); }

void* operator new(std::size_t bytes, std::align_val_t alignment) {
  const auto a = static_cast<std::size_t>(alignment);
  // aligned_alloc wants a multiple of the alignment.
  return allocate_advised(bytes, [a](std::size_t n) -> void* {
    return n > SIZE_MAX - a ? nullptr : std::aligned_alloc(a, (n + a - 1) / a * a);
  });
}

#endif  // !MESHMRF_KEEP_OPERATOR_NEW
