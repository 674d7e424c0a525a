// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/label.hpp>
#include <mrf/random.hpp>
#include <mrf/select_labels.hpp>
#include <mrf/site_order.hpp>

#include "../support/test_support.hpp"

namespace mrf {
namespace {

// A random permutation of 0 … n − 1 (Fisher–Yates), fixed by the seed.
std::vector<SiteIndex> shuffled_indices(std::size_t n, std::uint64_t seed) {
  std::vector<SiteIndex> p(n);
  std::iota(p.begin(), p.end(), SiteIndex{0});
  SplitMix64 rng(seed);
  for (std::size_t i = n - 1; i > 0; --i) std::swap(p[i], p[rng.next() % (i + 1)]);
  return p;
}

// The torus grid with its sites shuffled: site p[i] of the grid is site i.
SiteGraph shuffled_torus(int w, int h, const std::vector<SiteIndex>& p) {
  std::vector<SiteIndex> rank(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) rank[p[i]] = static_cast<SiteIndex>(i);
  std::vector<Triple> t = test::torus_grid_triangles(w, h);
  for (Triple& c : t)
    for (SiteIndex& s : c) s = rank[s];
  return SiteGraph(p.size(), {}, std::move(t));
}

std::set<std::pair<SiteIndex, int>> row(const SiteGraph& g, SiteIndex s, const std::vector<SiteIndex>& rename) {
  std::set<std::pair<SiteIndex, int>> out;
  const auto sites = g.neighbours(s);
  const auto cliques = g.cliques_with(s);
  for (std::size_t e = 0; e < sites.size(); ++e)
    out.insert({rename.empty() ? sites[e] : rename[sites[e]], 1000 * cliques[e].triples + cliques[e].pairs});
  return out;
}

TEST(SiteOrder, BreadthFirstOrderIsAPermutationWithNeighboursNearby) {
  const int w = 64, h = 64;
  const SiteGraph g = shuffled_torus(w, h, shuffled_indices(w * h, 5));
  const std::vector<SiteIndex> order = breadth_first_order(g);
  std::vector<SiteIndex> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<SiteIndex> all(g.size());
  std::iota(all.begin(), all.end(), SiteIndex{0});
  EXPECT_EQ(sorted, all);
  // Renumbered, a site's neighbours lie within a few breadth-first levels (a
  // level of this torus has at most 4·64 sites); shuffled, they do not.
  const SiteGraph r = permute_sites(g, order);
  std::size_t far_before = 0, far_after = 0;
  for (SiteIndex s = 0; s < g.size(); ++s) {
    for (const SiteIndex t : g.neighbours(s)) far_before += (s > t ? s - t : t - s) > 4 * 64;
    for (const SiteIndex t : r.neighbours(s)) far_after += (s > t ? s - t : t - s) > 4 * 64;
  }
  EXPECT_EQ(far_after, 0u);
  EXPECT_GT(far_before, g.neighbour_sites().size() / 2);
}

TEST(SiteOrder, BreadthFirstOrderCoversEveryComponent) {
  // A triangle, two isolated sites and a pair, listed out of order: each
  // component from the last site a search from its lowest site reaches.
  const SiteGraph g(7, {{5, 6}}, {{4, 2, 0}});
  EXPECT_EQ(breadth_first_order(g), (std::vector<SiteIndex>{4, 0, 2, 1, 3, 6, 5}));
  // A path 0 - 1 - 2 - 3 - 4 is run from its end 4.
  const SiteGraph path(5, {{0, 1}, {1, 2}, {2, 3}, {3, 4}}, {});
  EXPECT_EQ(breadth_first_order(path), (std::vector<SiteIndex>{4, 3, 2, 1, 0}));
}

TEST(SiteOrder, PermuteSitesKeepsEveryCliqueAndWeight) {
  const std::vector<Pair> pairs = {{0, 1}, {1, 4}, {2, 3}, {4, 5}};
  const std::vector<Triple> triples = {{0, 2, 4}, {1, 3, 5}, {0, 1, 2}};
  const SiteGraph g(6, pairs, {0.5, 2.0, 1.5, 3.0}, triples, {1.25, 0.75, 4.0});
  const std::vector<SiteIndex> order = {3, 5, 0, 2, 1, 4};  // new site i is old site order[i]
  std::vector<SiteIndex> rank(6);
  for (SiteIndex i = 0; i < 6; ++i) rank[order[i]] = i;
  const SiteGraph r = permute_sites(g, order);
  ASSERT_EQ(r.size(), 6u);
  ASSERT_TRUE(r.weighted());
  for (SiteIndex s = 0; s < 6; ++s) EXPECT_EQ(row(r, rank[s], {}), row(g, s, rank)) << "site " << s;
  // Each clique, renamed, carries its weight.
  auto weight_of = [](const SiteGraph& graph, auto clique, const auto& list, std::span<const double> weights) {
    std::sort(clique.begin(), clique.end());
    for (std::size_t i = 0; i < list.size(); ++i) {
      auto c = list[i];
      std::sort(c.begin(), c.end());
      if (c == clique) return weights[i];
    }
    ADD_FAILURE() << "clique missing from a graph of " << graph.size() << " sites";
    return -1.0;
  };
  for (std::size_t i = 0; i < pairs.size(); ++i)
    EXPECT_EQ(weight_of(r, Pair{rank[pairs[i][0]], rank[pairs[i][1]]}, r.pairs(), r.pair_weights()),
              g.pair_weights()[i]);
  for (std::size_t i = 0; i < triples.size(); ++i)
    EXPECT_EQ(weight_of(r, Triple{rank[triples[i][0]], rank[triples[i][1]], rank[triples[i][2]]}, r.triples(),
                        r.triple_weights()),
              g.triple_weights()[i]);
  // Listed by smallest new index.
  for (std::size_t i = 1; i < r.triples().size(); ++i)
    EXPECT_LE(*std::min_element(r.triples()[i - 1].begin(), r.triples()[i - 1].end()),
              *std::min_element(r.triples()[i].begin(), r.triples()[i].end()));
}

TEST(SiteOrder, PermuteSitesRefusesWhatIsNotAPermutation) {
  const SiteGraph g(3, {{0, 1}, {1, 2}}, {});
  EXPECT_THROW(permute_sites(g, std::vector<SiteIndex>{0, 1}), Error);
  EXPECT_THROW(permute_sites(g, std::vector<SiteIndex>{0, 1, 1}), Error);
  EXPECT_THROW(permute_sites(g, std::vector<SiteIndex>{0, 1, 3}), Error);
  EXPECT_EQ(permute_sites(g, std::vector<SiteIndex>{2, 1, 0}).size(), 3u);
}

TEST(SiteOrder, PoorLocalityOnlyForLargeScatteredGraphs) {
  const int w = 320, h = 320;  // 102,400 sites
  EXPECT_FALSE(has_poor_locality(test::torus_grid(w, h)));
  EXPECT_TRUE(has_poor_locality(shuffled_torus(w, h, shuffled_indices(w * h, 9))));
  EXPECT_FALSE(has_poor_locality(shuffled_torus(100, 100, shuffled_indices(100 * 100, 9))));  // fits in cache
}

// Planted slabs on the shuffled torus: observations of site i from its grid row.
Eigen::MatrixXd slab_observations(int w, int h, const std::vector<SiteIndex>& p, int C) {
  Labelling truth(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) truth[i] = static_cast<Label>((p[i] / w) * C / h);
  std::vector<double> means;
  for (int l = 0; l < C; ++l) means.push_back(1.0 * l);
  return test::planted_observations(truth, means, 0.8, 17);
}

// label() in breadth-first order is the run on the renumbered graph, its
// per-site results put back in the input's order.
TEST(SiteOrder, LabelInBreadthFirstOrderIsTheRenumberedRunMappedBack) {
  const int w = 48, h = 40, C = 3;
  const std::vector<SiteIndex> p = shuffled_indices(w * h, 3);
  const SiteGraph g = shuffled_torus(w, h, p);
  const Eigen::MatrixXd y = slab_observations(w, h, p, C);
  for (const Optimizer method : {Optimizer::expansion, Optimizer::anneal}) {
    LabelOptions o;
    o.labels = C;
    o.seed = 11;
    o.confidence = true;
    o.optimizer.method = method;
    o.optimizer.schedule.threads = 1;
    o.site_order = SiteOrder::breadth_first;
    const LabelResult r = label(g, y, o);
    EXPECT_EQ(r.site_order, SiteOrder::breadth_first);

    const std::vector<SiteIndex> order = breadth_first_order(g);
    LabelOptions in_input = o;
    in_input.site_order = SiteOrder::input;
    const LabelResult q = label(permute_sites(g, order), y(order, Eigen::all), in_input);
    EXPECT_EQ(q.site_order, SiteOrder::input);
    EXPECT_EQ(r.final_energy, q.final_energy);
    ASSERT_EQ(r.labels.size(), g.size());
    ASSERT_EQ(r.marginals.p.size(), g.size() * C);
    for (std::size_t i = 0; i < order.size(); ++i) {
      const SiteIndex s = order[i];
      ASSERT_EQ(r.labels[s], q.labels[i]) << "site " << s;
      ASSERT_EQ(r.kmeans_labels[s], q.kmeans_labels[i]);
      ASSERT_EQ(r.filtered_labels[s], q.filtered_labels[i]);
      ASSERT_EQ(r.confidence[s], q.confidence[i]);
      for (int l = 0; l < C; ++l) ASSERT_EQ(r.marginals.at(s, l), q.marginals.at(i, l));
    }
    // The energy of the labels as returned, on the input's graph, is the one reported.
    const Energy e(g, r.model, y);
    EXPECT_NEAR(e.total(r.labels), r.final_energy, 1e-9 * std::abs(r.final_energy));
  }
}

// The exact cut's minimum does not depend on the order of the sites.
TEST(SiteOrder, ExactCutGivesTheSameLabelsInEitherOrder) {
  const int w = 48, h = 40;
  const std::vector<SiteIndex> p = shuffled_indices(w * h, 4);
  const SiteGraph g = shuffled_torus(w, h, p);
  const Eigen::MatrixXd y = slab_observations(w, h, p, 2);
  LabelOptions o;
  o.labels = 2;
  o.site_order = SiteOrder::input;
  const LabelResult a = label(g, y, o);
  o.site_order = SiteOrder::breadth_first;
  const LabelResult b = label(g, y, o);
  EXPECT_EQ(a.optimizer, Optimizer::exact);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_NEAR(a.final_energy, b.final_energy, 1e-9 * std::abs(a.final_energy));
}

TEST(SiteOrder, SelectLabelsRenumbersOnceAndMapsTheChoiceBack) {
  const int w = 40, h = 30;
  const std::vector<SiteIndex> p = shuffled_indices(w * h, 6);
  const SiteGraph g = shuffled_torus(w, h, p);
  const Eigen::MatrixXd y = slab_observations(w, h, p, 3);
  LabelOptions o;
  o.site_order = SiteOrder::breadth_first;
  std::size_t orders = 0;
  o.on_stage = [&orders](std::string_view s) { orders += s == "order"; };
  SelectLabelsOptions sel;
  sel.min_labels = 2, sel.max_labels = 4;
  const SelectLabelsResult r = select_labels(g, y, o, sel);
  EXPECT_EQ(orders, 1u);
  EXPECT_EQ(r.result.site_order, SiteOrder::breadth_first);

  const std::vector<SiteIndex> order = breadth_first_order(g);
  LabelOptions in_input = o;
  in_input.site_order = SiteOrder::input;
  const SelectLabelsResult q = select_labels(permute_sites(g, order), y(order, Eigen::all), in_input, sel);
  EXPECT_EQ(r.chosen, q.chosen);
  for (std::size_t i = 0; i < order.size(); ++i) ASSERT_EQ(r.result.labels[order[i]], q.result.labels[i]);
}

}  // namespace
}  // namespace mrf
