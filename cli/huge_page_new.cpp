// SPDX-License-Identifier: GPL-3.0-or-later
// The executable's global operator new and delete. A block of 4 MiB or more
// is a region of memory mapped for it alone: aligned to 2 MiB and advised for
// transparent huge pages before anything touches it, so that filling it costs
// one page fault per 2 MiB instead of one per 4 KiB. When such a block is
// freed its region stays mapped, and later large blocks take it (whole or in
// part) instead of new memory: the kernel zeroes every page it gives a
// process, and on a virtual machine that zeroing is a quarter to a third of
// `meshmrf label` on a mesh of a million vertices or more, which frees the
// file's text and the face soup after reading and the stages' scratch arrays
// after each stage, then fills the cut's networks. Free regions stay mapped
// unless memory runs out (then they are unmapped before an allocation fails):
// the command's peak is what it needs at once, plus the gaps no later block
// fits in.
//
// Smaller blocks come from malloc as with the default operator new, and go
// back to free. Under AddressSanitizer the sanitizer's own operators stay, so
// that it keeps checking that blocks are freed as they were allocated. This
// file belongs to the executable only: a program that embeds the library
// chooses its own allocation policy.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <thread>

#if defined(__SANITIZE_ADDRESS__)
#define MESHMRF_KEEP_OPERATOR_NEW 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MESHMRF_KEEP_OPERATOR_NEW 1
#endif
#endif

#if !defined(MESHMRF_KEEP_OPERATOR_NEW) && defined(__linux__)

#include <sys/mman.h>

namespace {

constexpr std::size_t large = std::size_t{4} << 20;  // blocks from the pool
constexpr std::size_t huge = std::size_t{2} << 20;   // the pool's granule and alignment

// The regions the pool has mapped, in address order, each held by one block
// or free; neighbouring free regions are merged. Constant-initialised and
// trivially destructible, so that it serves allocations before main and
// frees after the static destructors. A full table leaves further blocks to
// malloc.
struct Region {
  std::uintptr_t begin;
  std::size_t length;
  bool used;
};

struct Pool {
  static constexpr std::size_t capacity = 4096;
  Region regions[capacity];
  std::size_t count;
  std::atomic_flag busy;
};

constinit Pool pool{};

class Lock {
 public:
  Lock() {
    while (pool.busy.test_and_set(std::memory_order_acquire)) std::this_thread::yield();
  }
  ~Lock() { pool.busy.clear(std::memory_order_release); }
  Lock(const Lock&) = delete;
  Lock& operator=(const Lock&) = delete;
};

void insert_region(std::size_t at, Region r) {
  for (std::size_t i = pool.count; i > at; --i) pool.regions[i] = pool.regions[i - 1];
  pool.regions[at] = r;
  ++pool.count;
}

void erase_region(std::size_t at) {
  for (std::size_t i = at; i + 1 < pool.count; ++i) pool.regions[i] = pool.regions[i + 1];
  --pool.count;
}

// The first index whose region starts at or after `address`.
std::size_t lower_bound(std::uintptr_t address) {
  std::size_t lo = 0, hi = pool.count;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (pool.regions[mid].begin < address)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

// A free region of at least `length` bytes, the smallest, its front split off
// for the block; 0 if none.
std::uintptr_t take_free(std::size_t length) {
  std::size_t best = pool.count;
  for (std::size_t i = 0; i < pool.count; ++i) {
    const Region& r = pool.regions[i];
    if (!r.used && r.length >= length && (best == pool.count || r.length < pool.regions[best].length)) best = i;
  }
  if (best == pool.count) return 0;
  Region& r = pool.regions[best];
  if (r.length > length) {
    if (pool.count == Pool::capacity) return 0;
    const Region rest{r.begin + length, r.length - length, false};
    r.length = length;
    insert_region(best + 1, rest);
  }
  pool.regions[best].used = true;
  return pool.regions[best].begin;
}

// A new region of `length` bytes (a multiple of 2 MiB) aligned to 2 MiB and
// advised for huge pages, or 0 if it cannot be mapped. The kernel usually
// places a large mapping on a 2 MiB boundary, next to the last one: then it
// is taken as it is, so that regions mapped one after another lie side by
// side and join when freed; otherwise the mapping is made 2 MiB longer and
// trimmed to the boundary.
std::uintptr_t map_region(std::size_t length) {
  void* p = mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return 0;
  std::uintptr_t aligned = reinterpret_cast<std::uintptr_t>(p);
  if (aligned % huge != 0) {
    munmap(p, length);
    p = mmap(nullptr, length + huge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) return 0;
    const auto start = reinterpret_cast<std::uintptr_t>(p);
    aligned = (start + huge - 1) & ~(huge - 1);
    if (aligned > start) munmap(p, aligned - start);
    if (start + huge > aligned) munmap(reinterpret_cast<void*>(aligned + length), start + huge - aligned);
  }
#if defined(MADV_HUGEPAGE)
  madvise(reinterpret_cast<void*>(aligned), length, MADV_HUGEPAGE);  // advice: failure is harmless
#endif
  return aligned;
}

// Unmaps every free region; false if there was none.
bool unmap_free_regions() {
  Lock lock;
  bool any = false;
  for (std::size_t i = pool.count; i-- > 0;)
    if (!pool.regions[i].used) {
      munmap(reinterpret_cast<void*>(pool.regions[i].begin), pool.regions[i].length);
      erase_region(i);
      any = true;
    }
  return any;
}

// A block of `bytes` ≥ large from the pool, or null when the pool cannot
// give one (no memory to map, or its table full).
void* pool_allocate(std::size_t bytes) {
  if (bytes > SIZE_MAX - huge) return nullptr;
  const std::size_t length = (bytes + huge - 1) & ~(huge - 1);
  {
    Lock lock;
    if (const std::uintptr_t p = take_free(length)) return reinterpret_cast<void*>(p);
    if (pool.count == Pool::capacity) return nullptr;
  }
  const std::uintptr_t p = map_region(length);
  if (p == 0) return nullptr;
  Lock lock;
  if (pool.count == Pool::capacity) {
    munmap(reinterpret_cast<void*>(p), length);
    return nullptr;
  }
  insert_region(lower_bound(p), {p, length, true});
  return reinterpret_cast<void*>(p);
}

// Frees a block of the pool; false if `block` is not one.
bool pool_free(void* block) {
  const auto p = reinterpret_cast<std::uintptr_t>(block);
  if (p % huge != 0) return false;
  Lock lock;
  std::size_t i = lower_bound(p);
  if (i == pool.count || pool.regions[i].begin != p || !pool.regions[i].used) return false;
  pool.regions[i].used = false;
  const auto joins = [](const Region& a, const Region& b) { return !a.used && !b.used && a.begin + a.length == b.begin; };
  if (i + 1 < pool.count && joins(pool.regions[i], pool.regions[i + 1])) {
    pool.regions[i].length += pool.regions[i + 1].length;
    erase_region(i + 1);
  }
  if (i > 0 && joins(pool.regions[i - 1], pool.regions[i])) {
    pool.regions[i - 1].length += pool.regions[i].length;
    erase_region(i);
  }
  return true;
}

// Blocks from the pool where it gives one, else from `fallback` (malloc or
// aligned_alloc, as libstdc++'s defaults). When both fail, the pool's free
// regions are given back to the system and both tried again, then the new
// handler is called in between failures as the standard asks.
template <class Allocate>
void* allocate(std::size_t bytes, std::size_t alignment, Allocate fallback) {
  for (;;) {
    if (bytes >= large && alignment <= huge)
      if (void* block = pool_allocate(bytes)) return block;
    if (void* block = fallback(bytes == 0 ? 1 : bytes)) return block;
    if (unmap_free_regions()) continue;
    const std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

void* allocate_default(std::size_t bytes) {
  return allocate(bytes, alignof(std::max_align_t), [](std::size_t n) { return std::malloc(n); });
}

void* allocate_aligned(std::size_t bytes, std::align_val_t alignment) {
  const auto a = static_cast<std::size_t>(alignment);
  // aligned_alloc wants a multiple of the alignment.
  return allocate(bytes, a, [a](std::size_t n) -> void* {
    return n > SIZE_MAX - a ? nullptr : std::aligned_alloc(a, (n + a - 1) / a * a);
  });
}

void release(void* block) noexcept {
  if (block && !pool_free(block)) std::free(block);
}

}  // namespace

// Every replaceable form is defined here, so that none reaches another
// allocator (one preloaded, say) with a block of the pool.
void* operator new(std::size_t bytes) { return allocate_default(bytes); }
void* operator new[](std::size_t bytes) { return allocate_default(bytes); }
void* operator new(std::size_t bytes, std::align_val_t a) { return allocate_aligned(bytes, a); }
void* operator new[](std::size_t bytes, std::align_val_t a) { return allocate_aligned(bytes, a); }

void* operator new(std::size_t bytes, const std::nothrow_t&) noexcept {
  try {
    return allocate_default(bytes);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t bytes, const std::nothrow_t& t) noexcept { return ::operator new(bytes, t); }
void* operator new(std::size_t bytes, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return allocate_aligned(bytes, a);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t bytes, std::align_val_t a, const std::nothrow_t& t) noexcept {
  return ::operator new(bytes, a, t);
}

void operator delete(void* block) noexcept { release(block); }
void operator delete[](void* block) noexcept { release(block); }
void operator delete(void* block, std::size_t) noexcept { release(block); }
void operator delete[](void* block, std::size_t) noexcept { release(block); }
void operator delete(void* block, const std::nothrow_t&) noexcept { release(block); }
void operator delete[](void* block, const std::nothrow_t&) noexcept { release(block); }
void operator delete(void* block, std::align_val_t) noexcept { release(block); }
void operator delete[](void* block, std::align_val_t) noexcept { release(block); }
void operator delete(void* block, std::size_t, std::align_val_t) noexcept { release(block); }
void operator delete[](void* block, std::size_t, std::align_val_t) noexcept { release(block); }
void operator delete(void* block, std::align_val_t, const std::nothrow_t&) noexcept { release(block); }
void operator delete[](void* block, std::align_val_t, const std::nothrow_t&) noexcept { release(block); }

#endif  // !MESHMRF_KEEP_OPERATOR_NEW && __linux__
