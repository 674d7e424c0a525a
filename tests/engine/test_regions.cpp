// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/regions.hpp>

#include <algorithm>
#include <numeric>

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

TEST(Regions, MatchUnionFindOverEveryCliqueOnRandomGraphs) {
  // Reference: union-find over the sites of each pair and triple that share a
  // label; regions numbered by their lowest site.
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const int n = 5 + static_cast<int>(seed * 7 % 120), C = 1 + static_cast<int>(seed % 4);
    const test::RandomModel m = test::random_model(seed, n, C);
    SplitMix64 rng(seed + 1000);
    Labelling x(static_cast<std::size_t>(n));
    for (Label& l : x) l = static_cast<Label>(rng.next() % static_cast<std::uint64_t>(C));
    std::vector<std::size_t> parent(x.size());
    std::iota(parent.begin(), parent.end(), std::size_t{0});
    auto find = [&](std::size_t a) {
      while (parent[a] != a) a = parent[a];
      return a;
    };
    auto join = [&](SiteIndex a, SiteIndex b) {
      if (x[a] == x[b]) parent[std::max(find(a), find(b))] = std::min(find(a), find(b));
    };
    for (const Pair& p : m.graph.pairs()) join(p[0], p[1]);
    for (const Triple& t : m.graph.triples()) {
      join(t[0], t[1]);
      join(t[1], t[2]);
      join(t[0], t[2]);
    }
    std::vector<std::uint32_t> number(x.size(), 0), expected(x.size());
    std::uint32_t count = 0;
    for (std::size_t s = 0; s < x.size(); ++s) {
      const std::size_t root = find(s);  // the lowest site of its region
      if (root == s) number[s] = count++;
      expected[s] = number[root];
    }
    const Regions r = find_regions(m.graph, x);
    ASSERT_EQ(r.count(), count) << "seed " << seed;
    EXPECT_EQ(r.region, expected) << "seed " << seed;
    for (std::size_t s = 0; s < x.size(); ++s) EXPECT_EQ(r.labels[r.region[s]], x[s]);
    std::vector<std::size_t> sizes(count, 0);
    for (const std::uint32_t id : expected) ++sizes[id];
    EXPECT_EQ(r.sizes, sizes) << "seed " << seed;
  }
}
