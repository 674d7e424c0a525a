// SPDX-License-Identifier: GPL-3.0-or-later
// The executable's operator new and delete (cli/huge_page_new.cpp, linked
// into this test as into meshmrf): large blocks advised for transparent huge
// pages and their memory reused once freed, every block usable, the new
// handler honoured.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <new>
#include <set>
#include <utility>
#include <sstream>
#include <string>
#include <vector>

namespace {

// As in cli/huge_page_new.cpp: replaced on Linux, except under AddressSanitizer.
#if defined(__SANITIZE_ADDRESS__) || !defined(__linux__)
constexpr bool replaced = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool replaced = false;
#else
constexpr bool replaced = true;
#endif
#else
constexpr bool replaced = true;
#endif

// The VmFlags of the mapping of /proc/self/smaps that holds `address`, or
// "?" when no mapping does.
std::string mapping_flags(const void* address) {
  const auto a = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t begin = 0, end = 0;
    char dash = 0;
    std::istringstream header(line);
    if (header >> std::hex >> begin >> dash >> end && dash == '-') {
      inside = begin <= a && a < end;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line.substr(8) + " ";
  }
  return "?";
}

bool advised_for_huge_pages(const void* address) { return mapping_flags(address).find(" hg ") != std::string::npos; }

}  // namespace

TEST(HugePageNew, LargeBlocksAreAdvisedForHugePages) {
  if (!replaced) GTEST_SKIP() << "AddressSanitizer keeps its own operator new";
  {
    std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
    if (!thp) GTEST_SKIP() << "no transparent huge pages on this kernel";
  }
  const std::size_t n = std::size_t{64} << 20;
  auto block = std::make_unique<char[]>(n);  // value-initialised: written through
  EXPECT_TRUE(advised_for_huge_pages(block.get() + n / 2)) << mapping_flags(block.get() + n / 2);
  EXPECT_EQ(block[0], 0);
  EXPECT_EQ(block[n - 1], 0);

  struct alignas(64) Line {
    char bytes[64];
  };
  auto lines = std::make_unique<Line[]>(n / sizeof(Line));
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(lines.get()) % 64, 0u);
  EXPECT_TRUE(advised_for_huge_pages(lines.get() + n / sizeof(Line) / 2));
}

TEST(HugePageNew, FreedLargeBlocksAreReusedWholeOrInPart) {
  if (!replaced) GTEST_SKIP() << "AddressSanitizer keeps its own operator new";
  constexpr std::size_t MiB = std::size_t{1} << 20;
  // Sizes above any other test's blocks, so that the pool's best fit for
  // them is the region freed here whatever ran before in this process.
  char* a = static_cast<char*>(::operator new(302 * MiB - 5));
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a) % (2 * MiB), 0u);
  a[0] = 1;
  a[302 * MiB - 6] = 2;
  ::operator delete(a);
  char* b = static_cast<char*>(::operator new(301 * MiB));  // rounds up to the same 302 MiB
  EXPECT_EQ(b, a);
  ::operator delete(b);
  // In part: two blocks from the front of the free region, one after the other.
  char* c = static_cast<char*>(::operator new(150 * MiB));
  char* d = static_cast<char*>(::operator new(150 * MiB, std::align_val_t{4096}));
  EXPECT_EQ(c, a);
  EXPECT_EQ(d, a + 150 * MiB);
  std::memset(c, 3, 150 * MiB);  // each block usable to its end without touching the other
  std::memset(d, 4, 150 * MiB);
  EXPECT_EQ(c[150 * MiB - 1], 3);
  EXPECT_EQ(d[0], 4);
  // Freed, the parts join again into one region.
  ::operator delete(c);
  ::operator delete(d, std::align_val_t{4096});
  char* e = static_cast<char*>(::operator new(302 * MiB));
  EXPECT_EQ(e, a);
  ::operator delete(e);
  // Blocks cut from free regions never share memory, and freed in any order
  // they join again.
  std::set<std::pair<std::uintptr_t, std::size_t>> spans;  // start, size
  std::vector<char*> blocks;
  for (int i = 0; i < 30; ++i) {
    const std::size_t size = (5 + i % 4) * MiB;
    blocks.push_back(static_cast<char*>(::operator new(size)));
    std::memset(blocks.back(), i, size);
    spans.insert({reinterpret_cast<std::uintptr_t>(blocks.back()), size});
  }
  EXPECT_EQ(spans.size(), blocks.size());
  std::uintptr_t previous_end = 0;
  for (const auto& [start, size] : spans) {
    EXPECT_GE(start, previous_end);
    previous_end = start + size;
  }
  for (int i = 0; i < 30; ++i) EXPECT_EQ(blocks[i][0], static_cast<char>(i)) << "block " << i;
  for (std::size_t i = 0; i < blocks.size(); i += 2) ::operator delete(blocks[i]);
  for (std::size_t i = 1; i < blocks.size(); i += 2) ::operator delete(blocks[i], (5 + i % 4) * MiB);  // sized
  char* f = static_cast<char*>(::operator new(302 * MiB));
  EXPECT_EQ(f, a);
  ::operator delete(f, 302 * MiB);
}

TEST(HugePageNew, SmallBlocksAreOrdinary) {
  // Many small blocks, each usable and each freed by operator delete.
  for (int i = 0; i < 10000; ++i) {
    auto s = std::make_unique<std::string>(std::size_t(i % 300), 'x');
    ASSERT_EQ(s->size(), std::size_t(i % 300));
  }
  auto zero = std::unique_ptr<char>(static_cast<char*>(::operator new(0)));
  EXPECT_NE(zero.get(), nullptr);
}

namespace {
int handler_calls = 0;
void count_and_give_up() {
  ++handler_calls;
  std::set_new_handler(nullptr);  // the next failure throws
}
}  // namespace

TEST(HugePageNew, FailureCallsTheNewHandlerThenThrows) {
  if (!replaced) GTEST_SKIP() << "AddressSanitizer keeps its own operator new";
  volatile std::size_t too_big = SIZE_MAX / 2;  // volatile: no warning on a constant size
  handler_calls = 0;
  std::set_new_handler(count_and_give_up);
  EXPECT_THROW(static_cast<void>(::operator new(too_big)), std::bad_alloc);
  EXPECT_EQ(handler_calls, 1);
  std::set_new_handler(count_and_give_up);
  EXPECT_THROW(static_cast<void>(::operator new(too_big * 2 + 1, std::align_val_t{64})), std::bad_alloc);
  EXPECT_EQ(handler_calls, 2);
  EXPECT_EQ(std::get_new_handler(), nullptr);
  // The nothrow form (libstdc++'s, on top of the replaced one) returns null.
  EXPECT_EQ(::operator new(too_big, std::nothrow), nullptr);
}
