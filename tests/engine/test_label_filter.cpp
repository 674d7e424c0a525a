// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/label_filter.hpp>

#include <gtest/gtest.h>

#include <mrf/error.hpp>
#include <mrf/random.hpp>

#include "test_support.hpp"

using namespace mrf;

TEST(LabelFilter, MedianOfSiteAndNeighbours) {
  // Star: centre 0 with neighbours 1..4 through pairs.
  const SiteGraph g(5, {{0, 1}, {0, 2}, {0, 3}, {0, 4}}, {});
  // Centre sees {0; 2, 2, 1, 0} -> sorted 0 0 1 2 2 -> median 1.
  const Labelling out = filter_labels(g, {0, 2, 2, 1, 0}, 3, FilterRule::median, 1);
  EXPECT_EQ(out[0], 1);
  // Leaf 1 sees {2; 0}: even count, middle labels 0 and 2, keeps its own 2.
  EXPECT_EQ(out[1], 2);
  // Leaf 3 sees {1; 0}: keeps 1.
  EXPECT_EQ(out[3], 1);
}

TEST(LabelFilter, EvenCountClampsToMiddleLabels) {
  const SiteGraph g(4, {{0, 1}, {0, 2}, {0, 3}}, {});
  // Centre label 0 sees {0; 2, 2, 1}: sorted 0 1 2 2, middle labels 1 and 2 -> 1.
  EXPECT_EQ(filter_labels(g, {0, 2, 2, 1}, 3, FilterRule::median, 1)[0], 1);
}

TEST(LabelFilter, RemovesIsolatedSpeckleOnGrid) {
  const SiteGraph g = test::torus_grid(10, 10);
  Labelling x(100, 0);
  x[55] = 1;
  const Labelling out = filter_labels(g, x, 2, FilterRule::median, 1);
  EXPECT_EQ(out, Labelling(100, 0));
  EXPECT_EQ(filter_labels(g, x, 2, FilterRule::majority, 1), Labelling(100, 0));
  EXPECT_EQ(filter_labels(g, x, 2, FilterRule::median, 0), x);
}

TEST(LabelFilter, MajorityVote) {
  const SiteGraph g(5, {{0, 1}, {0, 2}, {0, 3}, {0, 4}}, {});
  // Centre sees {0; 2, 2, 1, 1}: tie 2 vs 2 between labels 1 and 2 -> smallest (1).
  EXPECT_EQ(filter_labels(g, {0, 2, 2, 1, 1}, 3, FilterRule::majority, 1)[0], 1);
  // Own label among the tied ones is kept.
  EXPECT_EQ(filter_labels(g, {2, 2, 1, 1, 0}, 3, FilterRule::majority, 1)[0], 2);
}

TEST(LabelFilter, SameRuleForEveryNumberOfLabels) {
  // The star cases again with labels that leave room for more: the labels
  // must not depend on C.
  const SiteGraph g(5, {{0, 1}, {0, 2}, {0, 3}, {0, 4}}, {});
  for (int C : {3, 4, 5, 9}) {
    EXPECT_EQ(filter_labels(g, {0, 2, 2, 1, 0}, C, FilterRule::median, 1), (Labelling{1, 2, 2, 1, 0})) << C;
    EXPECT_EQ(filter_labels(g, {0, 2, 2, 1, 1}, C, FilterRule::majority, 1)[0], 1) << C;
    EXPECT_EQ(filter_labels(g, {2, 2, 1, 1, 0}, C, FilterRule::majority, 1)[0], 2) << C;
  }
}

TEST(LabelFilter, HubOfMoreThan65535Neighbours) {
  // 70,000 leaves of label 1 around a hub of label 0: the hub's count of
  // label 1 needs more than 16 bits, and the filter must still give it label 1.
  const SiteIndex leaves = 70000;
  std::vector<Pair> star;
  for (SiteIndex i = 1; i <= leaves; ++i) star.push_back({0, i});
  const SiteGraph g(leaves + 1, star, {});
  Labelling x(leaves + 1, 1);
  x[0] = 0;
  for (FilterRule rule : {FilterRule::median, FilterRule::majority}) {
    const Labelling out = filter_labels(g, x, 2, rule, 1);
    EXPECT_EQ(out[0], 1);
    EXPECT_EQ(out[1], 1);
  }
}

TEST(LabelFilter, SameLabelsOnAnyNumberOfThreads) {
  // More than one chunk of sites (32,768), both rules, two passes.
  const SiteGraph g = test::torus_grid(400, 250);
  Labelling x(g.size());
  SplitMix64 rng(3);
  for (Label& l : x) l = static_cast<Label>(rng.next() % 3);
  for (FilterRule rule : {FilterRule::median, FilterRule::majority}) {
    const Labelling one = filter_labels(g, x, 3, rule, 2, 1);
    EXPECT_NE(one, x);
    for (int threads : {2, 3, 0}) EXPECT_EQ(filter_labels(g, x, 3, rule, 2, threads), one) << threads;
  }
  EXPECT_THROW(filter_labels(g, x, 3, FilterRule::median, 1, -1), Error);
}
