// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/regions.hpp>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace mrf;

TEST(Regions, CountsConnectedRegionsOfEqualLabel) {
  // Path 0-1-2-3-4-5 (pairs) and an isolated site 6.
  const SiteGraph g(7, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}}, {});
  const Regions r = find_regions(g, {0, 0, 1, 1, 0, 0, 0});
  ASSERT_EQ(r.count(), 4u);
  EXPECT_EQ(r.region, (std::vector<std::uint32_t>{0, 0, 1, 1, 2, 2, 3}));
  EXPECT_EQ(r.sizes, (std::vector<std::size_t>{2, 2, 2, 1}));
  EXPECT_EQ(r.labels, (std::vector<Label>{0, 1, 0, 0}));
}

TEST(Regions, StripesOnATorusGrid) {
  // Four vertical bands on a 40 x 20 torus: the wrap-around joins nothing,
  // bands alternate labels 0 1 0 1, so four regions.
  const SiteGraph g = test::torus_grid(40, 20);
  Labelling x(g.size());
  for (std::size_t s = 0; s < g.size(); ++s) x[s] = static_cast<Label>(((s % 40) / 10) % 2);
  const Regions r = find_regions(g, x);
  EXPECT_EQ(r.count(), 4u);
  for (std::size_t sz : r.sizes) EXPECT_EQ(sz, 200u);
}

TEST(Regions, SmallRegionsMergeIntoTheirLargestNeighbour) {
  const SiteGraph g = test::torus_grid(30, 30);
  Labelling x(g.size(), 0);
  for (std::size_t s = 0; s < g.size(); ++s) x[s] = static_cast<Label>((s % 30) < 15 ? 0 : 1);
  // Speckles: single sites of label 2 inside both halves, and a 2-site blob.
  x[5 * 30 + 3] = 2;
  x[20 * 30 + 20] = 2;
  x[10 * 30 + 7] = 2;
  x[10 * 30 + 8] = 2;
  EXPECT_EQ(find_regions(g, x).count(), 5u);
  const Labelling merged = merge_small_regions(g, x, 3);
  const Regions r = find_regions(g, merged);
  EXPECT_EQ(r.count(), 2u);
  EXPECT_EQ(merged[5 * 30 + 3], 0);
  EXPECT_EQ(merged[20 * 30 + 20], 1);
  EXPECT_EQ(merged[10 * 30 + 8], 0);
  // Nothing below the threshold: unchanged.
  EXPECT_EQ(merge_small_regions(g, x, 1), x);
}

TEST(Regions, IsolatedComponentIsKept) {
  const SiteGraph g(3, {{0, 1}}, {});
  const Labelling merged = merge_small_regions(g, {0, 1, 1}, 5);
  // 0 and 1 merge into one region; site 2 has no neighbour and stays.
  const Regions r = find_regions(g, merged);
  EXPECT_EQ(r.count(), 2u);
  EXPECT_EQ(merged[0], merged[1]);
}
