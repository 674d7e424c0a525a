// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/detail/huge_pages.hpp>

#include <gtest/gtest.h>

#include <numeric>
#include <string>

using namespace mrf;

// HugeBuffer skips only the zero-fill of resize(n) / vector(n):
// construction with a value, copies and growth must keep every element.
template <class V>
void check_buffer() {
  V v(3, 9);
  EXPECT_EQ(v, V({9, 9, 9}));
  v.resize(5, 4);
  EXPECT_EQ(v, V({9, 9, 9, 4, 4}));
  v.resize(1 << 19);  // large: HugeBuffer's own mapping; entries unwritten
  std::iota(v.begin(), v.end(), 0);
  const V copy = v;
  EXPECT_EQ(copy.size(), std::size_t{1} << 19);
  EXPECT_EQ(copy[12345], 12345);
  V moved = std::move(v);
  moved.push_back(-1);
  EXPECT_EQ(moved.back(), -1);
  EXPECT_EQ(moved[(1 << 19) - 1], (1 << 19) - 1);
}

TEST(HugePages, BuffersKeepWhatIsWrittenAndGivenValues) {
  check_buffer<detail::HugeBuffer<int>>();
  check_buffer<detail::HugeVector<int>>();
}

TEST(HugePages, BuffersConstructClassElementsWithTheirArguments) {
  detail::HugeBuffer<std::string> s(2, "site");
  s.emplace_back(3, 'x');
  EXPECT_EQ(s[1], "site");
  EXPECT_EQ(s[2], "xxx");
  s.resize(4);  // a class type is still default-constructed
  EXPECT_EQ(s[3], "");
}
