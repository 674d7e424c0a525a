// SPDX-License-Identifier: GPL-3.0-or-later
// The minimum-cut optimizers against a plain α-expansion whose every move is
// the best of all 2^m moves (tiny models), and their independence from the
// numbering of the sites.

#include <mrf/graph_cut.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include <mrf/random.hpp>
#include <mrf/site_order.hpp>

#include "test_support.hpp"

using namespace mrf;

namespace {

// α-expansion by enumeration: each move tries every subset of the sites not
// labelled α and keeps the one of least U (the first found on equal U);
// the same cycle order, skipping and acceptance rule as alpha_expansion.
Labelling enumerated_expansion(const Energy& e, Labelling x, int max_cycles) {
  const int C = e.labels();
  std::vector<std::size_t> tried_at(static_cast<std::size_t>(C), SIZE_MAX);
  std::size_t version = 0;
  double current = e.total(x);
  for (int cycle = 1; cycle <= max_cycles; ++cycle) {
    bool improved = false;
    for (int alpha = 0; alpha < C; ++alpha) {
      if (tried_at[alpha] == version) continue;
      std::vector<std::size_t> free;
      for (std::size_t s = 0; s < x.size(); ++s)
        if (x[s] != alpha) free.push_back(s);
      Labelling best = x;
      double best_energy = current;
      for (std::uint64_t subset = 1; subset < (std::uint64_t{1} << free.size()); ++subset) {
        Labelling y = x;
        for (std::size_t k = 0; k < free.size(); ++k)
          if (subset >> k & 1) y[free[k]] = static_cast<Label>(alpha);
        if (const double u = e.total(y); u < best_energy) best = y, best_energy = u;
      }
      if (best_energy < current - 1e-12 * std::max(1.0, std::abs(current))) {
        x = best;
        current = best_energy;
        improved = true;
        ++version;
      }
      tried_at[alpha] = version;
    }
    if (!improved) break;
  }
  return x;
}

// The same model with site s renamed perm[s]: cliques, weights, observations.
struct Renamed {
  SiteGraph graph;
  Eigen::MatrixXd y;
};
Renamed renamed(const SiteGraph& g, const Eigen::MatrixXd& y, const std::vector<SiteIndex>& perm) {
  std::vector<Pair> pairs = g.pairs();
  std::vector<Triple> triples = g.triples();
  for (Pair& p : pairs)
    for (SiteIndex& s : p) s = perm[s];
  for (Triple& t : triples)
    for (SiteIndex& s : t) s = perm[s];
  Renamed r;
  if (g.weighted()) {
    const auto w2 = g.pair_weights(), w3 = g.triple_weights();
    r.graph = SiteGraph(g.size(), pairs, std::vector<double>(w2.begin(), w2.end()), triples,
                        std::vector<double>(w3.begin(), w3.end()));
  } else {
    r.graph = SiteGraph(g.size(), pairs, triples);
  }
  r.y.resize(y.rows(), y.cols());
  for (std::size_t s = 0; s < g.size(); ++s) r.y.row(perm[s]) = y.row(static_cast<Eigen::Index>(s));
  return r;
}

std::vector<SiteIndex> random_permutation(std::size_t n, std::uint64_t seed) {
  std::vector<SiteIndex> p(n);
  std::iota(p.begin(), p.end(), SiteIndex{0});
  SplitMix64 rng(seed);
  for (std::size_t i = n; i > 1; --i) std::swap(p[i - 1], p[rng.next() % i]);
  return p;
}

Labelling renamed_labels(const Labelling& x, const std::vector<SiteIndex>& perm) {
  Labelling out(x.size());
  for (std::size_t s = 0; s < x.size(); ++s) out[perm[s]] = x[s];
  return out;
}

// A planted C-label problem on a w by w torus grid.
struct Planted {
  SiteGraph graph;
  Model model;
  Eigen::MatrixXd y;
};
Planted planted(int w, int C, double sigma, std::uint64_t seed) {
  Planted p{test::torus_grid(w, w), {}, {}};
  Labelling truth(p.graph.size());
  for (std::size_t s = 0; s < truth.size(); ++s) truth[s] = static_cast<Label>((s % w) * C / w);
  std::vector<double> means;
  for (int l = 0; l < C; ++l) means.push_back(l);
  p.y = test::planted_observations(truth, means, sigma, seed);
  p.model.alpha.assign(C, 0.5);
  p.model.beta = 0.4;
  for (int l = 0; l < C; ++l)
    p.model.gaussians.push_back({Eigen::VectorXd::Constant(1, l), Eigen::MatrixXd::Constant(1, 1, sigma * sigma)});
  return p;
}

}  // namespace

TEST(GraphCut, EveryExpansionMoveIsTheBestOfAllMoves) {
  int compared = 0, moved = 0;
  for (const bool weighted : {false, true})
    for (const int C : {2, 3, 4, 6})  // 6: labels beyond those whose networks are kept
      for (std::uint64_t seed = 1; seed <= 30; ++seed) {
        const int n = 7 + static_cast<int>(seed % 3);
        const test::RandomModel m = test::random_model(seed * 104729 + C, n, C, weighted);
        const Energy e(m.graph, m.model, m.y);
        Labelling start(static_cast<std::size_t>(n));
        for (int s = 0; s < n; ++s) start[s] = static_cast<Label>((s * 7 + seed) % C);
        const OptimizeResult r = alpha_expansion(e, start, {.max_cycles = 20});
        const Labelling expected = enumerated_expansion(e, start, 20);
        ASSERT_EQ(r.labels, expected) << "C " << C << " seed " << seed << " weighted " << weighted;
        ASSERT_DOUBLE_EQ(r.energy, e.total(r.labels));
        ++compared;
        moved += r.labels != start;
      }
  EXPECT_GT(moved, compared / 2);  // the moves were not all empty
}

TEST(GraphCut, TheExactMinimumIsTheEnumeratedOne) {
  for (const bool weighted : {false, true})
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      const test::RandomModel m = test::random_model(seed * 7 + 1, 11, 2, weighted);
      const Energy e(m.graph, m.model, m.y);
      const test::BruteForce best = test::brute_force(e);
      const OptimizeResult r = minimize_exact(e);
      ASSERT_EQ(r.labels, best.labels) << "seed " << seed << " weighted " << weighted;
      ASSERT_DOUBLE_EQ(r.energy, best.energy);
    }
}

// The cut runs in an order of its own: the sites' numbering changes nothing.
TEST(GraphCut, RenumberedSitesGiveTheRenumberedLabelling) {
  for (const bool weighted : {false, true})
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const test::RandomModel m = test::random_model(seed * 31 + 5, 40, 3, weighted);
      const std::vector<SiteIndex> perm = random_permutation(40, seed);
      const Renamed r = renamed(m.graph, m.y, perm);
      const Energy e(m.graph, m.model, m.y), er(r.graph, m.model, r.y);
      const Labelling start(40, 0);
      const OptimizeResult a = alpha_expansion(e, start), b = alpha_expansion(er, start);
      ASSERT_EQ(renamed_labels(a.labels, perm), b.labels) << "seed " << seed;
      ASSERT_NEAR(a.energy, b.energy, 1e-9 * std::max(1.0, std::abs(a.energy)));
    }
  // 70 x 70 runs in the input's order; 260 x 260 (over 2^16 sites) shuffled
  // runs in a breadth-first order of its own (relations copied), unshuffled in
  // the input's (relations read from the graph), weighted or not.
  for (const bool weighted : {false, true}) {
    for (const int C : {2, 3}) {
      Planted p = planted(C == 2 ? 70 : 260, C, 0.8, 3 + C);
      if (weighted) {
        SplitMix64 rng(11 + C);
        std::vector<double> w3(p.graph.triples().size());
        for (double& w : w3) w = rng.uniform() < 0.2 ? 0.0 : 3.0 * rng.uniform();
        p.graph = p.graph.with_weights({}, w3);
      }
      const std::vector<SiteIndex> perm = random_permutation(p.graph.size(), 17);
      const Renamed r = renamed(p.graph, p.y, perm);
      ASSERT_FALSE(has_poor_locality(p.graph));
      ASSERT_EQ(has_poor_locality(r.graph), C == 3);
      const Energy e(p.graph, p.model, p.y), er(r.graph, p.model, r.y);
      const Labelling start(p.graph.size(), 0);
      const OptimizeResult a = alpha_expansion(e, start), b = alpha_expansion(er, start);
      EXPECT_EQ(renamed_labels(a.labels, perm), b.labels) << "C " << C << " weighted " << weighted;
      EXPECT_LT(a.energy, e.total(start));
      if (C == 2) EXPECT_EQ(renamed_labels(minimize_exact(e).labels, perm), minimize_exact(er).labels);
      // The networks filled on several threads: the same moves, bit for bit.
      for (const int threads : {2, 3}) {
        const OptimizeResult t = alpha_expansion(er, start, {.threads = threads});
        EXPECT_EQ(t.labels, b.labels) << "threads " << threads;
        EXPECT_EQ(t.trace, b.trace) << "threads " << threads;
        if (C == 2) EXPECT_EQ(minimize_exact(er, threads).labels, minimize_exact(er).labels);
      }
    }
  }
}

TEST(GraphCut, FirstCutsInPartsGiveTheSameMovesOnAnyThreadCount) {
  // 725 x 725 = 525,625 sites: each network's first cut is pushed in two
  // ranges (min_cut.hpp); in the input's order and, shuffled, in a
  // breadth-first order of the cut's own, the same labelling.
  const Planted p = planted(725, 3, 0.8, 29);
  const std::vector<SiteIndex> perm = random_permutation(p.graph.size(), 31);
  const Renamed r = renamed(p.graph, p.y, perm);
  const Energy e(p.graph, p.model, p.y), er(r.graph, p.model, r.y);
  const Labelling start(p.graph.size(), 0);
  const OptimizeResult a = alpha_expansion(e, start), b = alpha_expansion(er, start);
  EXPECT_EQ(renamed_labels(a.labels, perm), b.labels);
  EXPECT_LT(a.energy, e.total(start));
  for (const int threads : {2, 3}) {
    const OptimizeResult t = alpha_expansion(e, start, {.threads = threads});
    EXPECT_EQ(t.labels, a.labels) << "threads " << threads;
    EXPECT_EQ(t.trace, a.trace) << "threads " << threads;
  }
  const OptimizeResult t = alpha_expansion(er, start, {.threads = 2});
  EXPECT_EQ(t.labels, b.labels);
  EXPECT_EQ(t.trace, b.trace);
}

TEST(GraphCut, EmptyAndOneLabelModels) {
  const SiteGraph empty(0, {}, {});
  Model m;
  m.alpha = {0.0, 0.0};
  m.beta = 1.0;
  const Energy e(empty, m, Eigen::MatrixXd(0, 1));
  EXPECT_TRUE(minimize_exact(e).labels.empty());
  EXPECT_TRUE(alpha_expansion(e, {}).labels.empty());
  // Sites without any clique: each takes its best unary label.
  const SiteGraph lone(3, {}, {});
  Model u;
  u.alpha = {0.0, -1.0, 0.5};
  const Energy el(lone, u, Eigen::MatrixXd(3, 1));
  EXPECT_EQ(alpha_expansion(el, Labelling(3, 2)).labels, Labelling(3, 1));
}
