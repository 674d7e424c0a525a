// SPDX-License-Identifier: GPL-3.0-or-later
// Clique weights: the graph's weighted sums, and every consumer of them
// against the same model with each clique listed as often as its weight.

#include <mrf/estimate.hpp>
#include <mrf/estimate_model.hpp>
#include <mrf/icm.hpp>
#include <mrf/optimize.hpp>
#include <mrf/site_graph.hpp>

#include <map>
#include <vector>

#include <gtest/gtest.h>

#include <mrf/error.hpp>

#include "temp_dir.hpp"
#include "test_support.hpp"

using namespace mrf;

namespace {

const NeighbourWeights* find_weights(const SiteGraph& g, SiteIndex s, SiteIndex t) {
  const auto sites = g.neighbour_sites();
  for (std::uint32_t e = g.neighbour_offsets()[s]; e < g.neighbour_offsets()[s + 1]; ++e)
    if (sites[e] == t) return &g.neighbour_weights()[e];
  return nullptr;
}

// The weighted sums of every relation straight from the clique lists.
std::map<std::pair<SiteIndex, SiteIndex>, std::pair<double, double>> naive_sums(
    const std::vector<Pair>& pairs, const std::vector<double>& w2, const std::vector<Triple>& triples,
    const std::vector<double>& w3) {
  std::map<std::pair<SiteIndex, SiteIndex>, std::pair<double, double>> out;
  for (std::size_t i = 0; i < triples.size(); ++i)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (a != b) out[{triples[i][a], triples[i][b]}].first += w3[i];
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    out[{pairs[i][0], pairs[i][1]}].second += w2[i];
    out[{pairs[i][1], pairs[i][0]}].second += w2[i];
  }
  return out;
}

// A random graph of n sites with weights of 1 or 2 (about a third 2), and the
// same graph unweighted with every clique of weight 2 listed twice.
struct Doubled {
  SiteGraph weighted, listed;
};

Doubled doubled_graph(std::uint64_t seed, std::size_t n, std::size_t cliques) {
  SplitMix64 rng(seed);
  auto pick = [&] { return static_cast<SiteIndex>(rng.next() % n); };
  std::vector<Pair> pairs, pairs2;
  std::vector<Triple> triples, triples2;
  std::vector<double> w2, w3;
  for (std::size_t i = 0; i < cliques; ++i) {
    const SiteIndex a = pick(), b = pick(), c = pick();
    const bool twice = rng.uniform() < 0.35;
    if (a != b && b != c && a != c) {
      triples.push_back({a, b, c});
      w3.push_back(twice ? 2.0 : 1.0);
      for (int k = 0; k <= int{twice}; ++k) triples2.push_back({a, b, c});
    } else if (a != b) {
      pairs.push_back({a, b});
      w2.push_back(twice ? 2.0 : 1.0);
      for (int k = 0; k <= int{twice}; ++k) pairs2.push_back({a, b});
    }
  }
  return {SiteGraph(n, pairs, w2, triples, w3), SiteGraph(n, pairs2, triples2)};
}

Model two_gaussians(int C, double beta, double beta2) {
  Model m;
  m.beta = beta;
  m.beta2 = beta2;
  for (int l = 0; l < C; ++l) {
    m.alpha.push_back(0.1 * l);
    m.gaussians.push_back({Eigen::VectorXd::Constant(1, l), Eigen::MatrixXd::Constant(1, 1, 0.6)});
  }
  return m;
}

}  // namespace

TEST(WeightedSiteGraph, UnweightedGraphsHaveWeightsOfOne) {
  const SiteGraph g(5, {{3, 4}}, {{0, 1, 2}, {2, 3, 0}});
  EXPECT_FALSE(g.weighted());
  EXPECT_TRUE(g.neighbour_weights().empty());
  EXPECT_EQ(std::vector<double>(g.pair_weights().begin(), g.pair_weights().end()), std::vector<double>{1.0});
  EXPECT_EQ(std::vector<double>(g.triple_weights().begin(), g.triple_weights().end()),
            (std::vector<double>{1.0, 1.0}));
  // Weights given as all 1 are the unweighted graph.
  const SiteGraph ones(5, {{3, 4}}, {1.0}, {{0, 1, 2}, {2, 3, 0}}, {1.0, 1.0});
  EXPECT_FALSE(ones.weighted());
  EXPECT_FALSE(g.with_weights({}, {}).weighted());
  EXPECT_TRUE(SiteGraph().pair_weights().empty());
}

TEST(WeightedSiteGraph, RelationsSumTheWeightsOfTheirCliques) {
  // 0-1-2 (0.5) and 2-3-0 (2) share edge 0-2; pair 3-4 (3); pair 0-1 (0) on a triangle's edge.
  const SiteGraph g(5, {{3, 4}, {0, 1}}, {3.0, 0.0}, {{0, 1, 2}, {2, 3, 0}}, {0.5, 2.0});
  ASSERT_TRUE(g.weighted());
  ASSERT_EQ(g.neighbour_weights().size(), g.neighbour_sites().size());
  EXPECT_EQ(find_weights(g, 0, 2)->triples, 2.5);
  EXPECT_EQ(find_weights(g, 2, 0)->triples, 2.5);
  EXPECT_EQ(find_weights(g, 0, 1)->triples, 0.5);
  EXPECT_EQ(find_weights(g, 0, 1)->pairs, 0.0);
  EXPECT_EQ(find_weights(g, 1, 0)->pairs, 0.0);
  EXPECT_EQ(find_weights(g, 0, 3)->triples, 2.0);
  EXPECT_EQ(find_weights(g, 4, 3)->pairs, 3.0);
  EXPECT_EQ(find_weights(g, 4, 3)->triples, 0.0);
  // The counts stay the multiplicities; a weight of 0 keeps its relation.
  EXPECT_EQ(g.degree(1), 2u);
  EXPECT_EQ(g.cliques_with(0)[0].pairs, 1);  // 0 → 1
  EXPECT_EQ(std::vector<double>(g.pair_weights().begin(), g.pair_weights().end()), (std::vector<double>{3.0, 0.0}));
  // with_weights gives the graph the constructor gives.
  const SiteGraph h = SiteGraph(5, {{3, 4}, {0, 1}}, {{0, 1, 2}, {2, 3, 0}}).with_weights({3.0, 0.0}, {0.5, 2.0});
  ASSERT_EQ(h.neighbour_weights().size(), g.neighbour_weights().size());
  for (std::size_t e = 0; e < g.neighbour_weights().size(); ++e) {
    EXPECT_EQ(h.neighbour_weights()[e].triples, g.neighbour_weights()[e].triples);
    EXPECT_EQ(h.neighbour_weights()[e].pairs, g.neighbour_weights()[e].pairs);
  }
  // Only the triples weighted: the pairs' weights are 1.
  const SiteGraph t = g.with_weights({}, {0.5, 2.0});
  EXPECT_EQ(find_weights(t, 4, 3)->pairs, 1.0);
  EXPECT_EQ(t.pair_weights()[1], 1.0);
}

TEST(WeightedSiteGraph, BadWeightsNameTheClique) {
  const std::vector<Pair> pairs{{0, 1}, {1, 2}};
  const std::vector<Triple> triples{{0, 1, 2}};
  EXPECT_CONTAINS(test::error_of([&] { SiteGraph(3, pairs, {1.0, -0.5}, triples, {}); }),
                  "2-site clique 1: weight -0.5");
  EXPECT_CONTAINS(test::error_of([&] { SiteGraph(3, pairs, {}, triples, {NAN}); }), "3-site clique 0: weight nan");
  EXPECT_CONTAINS(test::error_of([&] { SiteGraph(3, pairs, {INFINITY, 1.0}, triples, {}); }),
                  "2-site clique 0: weight inf");
  EXPECT_CONTAINS(test::error_of([&] { SiteGraph(3, pairs, {1.0}, triples, {}); }), "1 weights for 2 2-site cliques");
  const SiteGraph g(3, pairs, triples);
  EXPECT_CONTAINS(test::error_of([&] { (void)g.with_weights({}, {-1.0}); }), "3-site clique 0: weight -1");
}

TEST(WeightedSiteGraph, SumsMatchANaiveSumOnAnyThreadCount) {
  // More than 2^16 cliques: the parallel sums run in several parts.
  const int w = 300, h = 120;
  const std::vector<Triple> triples = test::torus_grid_triangles(w, h);
  std::vector<Pair> pairs;
  for (SiteIndex s = 0; s + 7 < static_cast<SiteIndex>(w * h); s += 3) pairs.push_back({s, s + 7});
  SplitMix64 rng(3);
  std::vector<double> w3(triples.size()), w2(pairs.size());
  for (double& x : w3) x = rng.uniform() < 0.1 ? 0.0 : 3.0 * rng.uniform();
  for (double& x : w2) x = 2.0 * rng.uniform();
  const SiteGraph one(static_cast<std::size_t>(w * h), pairs, w2, triples, w3, 1);
  const auto sums = naive_sums(pairs, w2, triples, w3);
  std::size_t checked = 0;
  for (SiteIndex s = 0; s < one.size(); ++s)
    for (std::uint32_t e = one.neighbour_offsets()[s]; e < one.neighbour_offsets()[s + 1]; ++e) {
      const auto& [t3, t2] = sums.at({s, one.neighbour_sites()[e]});
      ASSERT_NEAR(one.neighbour_weights()[e].triples, t3, 1e-12);
      ASSERT_NEAR(one.neighbour_weights()[e].pairs, t2, 1e-12);
      ++checked;
    }
  EXPECT_EQ(checked, sums.size());
  for (int threads : {2, 3, 0}) {
    const SiteGraph many(static_cast<std::size_t>(w * h), pairs, w2, triples, w3, threads);
    std::size_t differ = 0;
    for (std::size_t e = 0; e < one.neighbour_weights().size(); ++e)
      differ += many.neighbour_weights()[e].triples != one.neighbour_weights()[e].triples ||
                many.neighbour_weights()[e].pairs != one.neighbour_weights()[e].pairs;
    EXPECT_EQ(differ, 0u) << threads;
    // The weighted energy is the same on any number of threads too.
    Labelling x(one.size());
    for (std::size_t s = 0; s < x.size(); ++s) x[s] = static_cast<Label>((s * 13 / 700) % 3);
    const Model m = two_gaussians(3, 0.4, 0.3);
    const Eigen::MatrixXd y = test::planted_observations(x, {0.0, 1.0, 2.0}, 1.0, 1);
    const Energy e(one, m, y);
    EXPECT_EQ(e.total(x, threads), e.total(x, 1)) << threads;
  }
}

// A weight of 2 is the clique listed twice: the same energies, the same
// optimizer results (every kernel), the same estimates.
TEST(WeightedCliques, WeightTwoIsTheCliqueListedTwice) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const Doubled d = doubled_graph(seed, 400, 700);
    ASSERT_TRUE(d.weighted.weighted());
    ASSERT_FALSE(d.listed.weighted());
    for (int C : {2, 3}) {
      Labelling truth(400);
      for (std::size_t s = 0; s < truth.size(); ++s) truth[s] = static_cast<Label>((s / 40) % C);
      std::vector<double> means;
      for (int l = 0; l < C; ++l) means.push_back(l);
      const Eigen::MatrixXd y = test::planted_observations(truth, means, 0.8, seed);
      const Model m = two_gaussians(C, 0.35, 0.25);
      const Energy ew(d.weighted, m, y), el(d.listed, m, y);
      EXPECT_EQ(ew.total(truth), el.total(truth));
      for (SiteIndex s = 0; s < 400; s += 7) EXPECT_EQ(ew.local(truth, s, 1), el.local(truth, s, 1));
      const Labelling start(400, 0);
      for (Optimizer method : {Optimizer::anneal, Optimizer::gibbs, Optimizer::icm, Optimizer::exact,
                               Optimizer::expansion}) {
        if (method == Optimizer::exact && C > 2) continue;
        OptimizeOptions o;
        o.method = method;
        o.schedule.seed = seed;
        const OptimizeResult rw = optimize(ew, start, o), rl = optimize(el, start, o);
        const std::string what = std::string(to_string(method)) + " C " + std::to_string(C) + " seed " +
                                 std::to_string(seed);
        EXPECT_EQ(rw.labels, rl.labels) << what;
        EXPECT_EQ(rw.energy, rl.energy) << what;
        EXPECT_EQ(rw.trace, rl.trace) << what;
      }
      const PriorEstimate de_w = estimate_prior(d.weighted, truth, C), de_l = estimate_prior(d.listed, truth, C);
      EXPECT_DOUBLE_EQ(de_w.beta, de_l.beta);
      EXPECT_DOUBLE_EQ(de_w.beta2, de_l.beta2);
      const PriorEstimate pl_w = estimate_prior_mpl(d.weighted, truth, C), pl_l = estimate_prior_mpl(d.listed, truth, C);
      EXPECT_NEAR(pl_w.beta, pl_l.beta, 1e-9);
      EXPECT_NEAR(pl_w.beta2, pl_l.beta2, 1e-9);
      EXPECT_EQ(island_scale(d.weighted, m.gaussians, 0.3, 0.2), island_scale(d.listed, m.gaussians, 0.3, 0.2));
    }
  }
}

// A weight of 0 is a clique that costs nothing: the energy of the graph
// without it, and the optimizers' minima of that graph.
TEST(WeightedCliques, WeightZeroIsTheCliqueAbsent) {
  const std::vector<Triple> triples{{0, 1, 2}, {1, 2, 3}, {2, 3, 4}, {3, 4, 5}};
  const std::vector<Pair> pairs{{0, 5}, {1, 4}};
  const SiteGraph zero(6, pairs, {0.0, 1.0}, triples, {1.0, 0.0, 1.0, 1.0});
  const SiteGraph absent(6, {{1, 4}}, {{0, 1, 2}, {2, 3, 4}, {3, 4, 5}});
  Eigen::MatrixXd y(6, 1);
  y << 0.1, 0.9, 0.4, 0.6, 1.1, 0.0;
  const Model m = two_gaussians(2, 0.6, 0.8);
  const Energy ez(zero, m, y), ea(absent, m, y);
  for (int code = 0; code < 64; ++code) {
    Labelling x(6);
    for (int s = 0; s < 6; ++s) x[s] = static_cast<Label>((code >> s) & 1);
    ASSERT_DOUBLE_EQ(ez.total(x), ea.total(x));
  }
  const OptimizeResult rz = optimize(ez, Labelling(6, 0), {Optimizer::exact});
  const OptimizeResult ra = optimize(ea, Labelling(6, 0), {Optimizer::exact});
  EXPECT_DOUBLE_EQ(rz.energy, ra.energy);
  // Every weight 0: no prior left, each site takes its best unary label.
  const SiteGraph none = zero.with_weights({0.0, 0.0}, {0.0, 0.0, 0.0, 0.0});
  const Energy en(none, m, y);
  const OptimizeResult r = optimize(en, Labelling(6, 0), {Optimizer::exact});
  for (SiteIndex s = 0; s < 6; ++s)
    EXPECT_EQ(r.labels[s], en.unary(s, 1) < en.unary(s, 0) ? 1 : 0) << s;
}

TEST(WeightedCliques, DerinElliottOnEqualWeightsScalesBeta) {
  const SiteGraph g = test::torus_grid(200, 200);
  const Labelling x = test::sample_prior(g, {1.0, 1.2}, 0.1, 0.0, 5);
  const PriorEstimate one = estimate_prior(g, x, 2);
  for (double w : {2.0, 0.3}) {
    const SiteGraph gw = g.with_weights({}, std::vector<double>(g.triples().size(), w));
    const PriorEstimate est = estimate_prior(gw, x, 2);
    ASSERT_FALSE(est.fallback);
    EXPECT_EQ(est.equations, one.equations) << w;
    EXPECT_NEAR(est.beta, one.beta / w, 1e-9 * one.beta / w) << w;
    EXPECT_NEAR(est.alpha[1], one.alpha[1], 1e-9) << w;
    PseudoLikelihoodOptions po;
    po.ridge = 1e-12;  // the ridge is not scale-free in β
    EXPECT_NEAR(estimate_prior_mpl(gw, x, 2, po).beta, estimate_prior_mpl(g, x, 2, po).beta / w, 1e-6) << w;
  }
}

// A field sampled from a prior whose weights vary continuously: both
// estimators recover β of the weighted model, and the weights matter (the
// unweighted estimate on the same field is further off).
TEST(WeightedCliques, EstimatorsRecoverAPlantedWeightedModel) {
  const SiteGraph plain = test::torus_grid(220, 220);
  SplitMix64 rng(8);
  std::vector<double> w3(plain.triples().size());
  for (double& w : w3) w = rng.uniform() < 0.5 ? 0.2 + 0.3 * rng.uniform() : 1.5 + rng.uniform();
  const SiteGraph g = plain.with_weights({}, w3);
  const double beta = 0.09;
  const Labelling x = test::sample_prior(g, {1.0, 1.3}, beta, 0.0, 31);
  const PriorEstimate de = estimate_prior(g, x, 2), pl = estimate_prior_mpl(g, x, 2);
  std::printf("weighted: beta %.3f -> DE %.4f (%zu equations), MPL %.4f; unweighted DE %.4f\n", beta, de.beta,
              de.equations, pl.beta, estimate_prior(plain, x, 2).beta);
  EXPECT_FALSE(de.fallback);
  EXPECT_NEAR(de.beta, beta, 0.1 * beta);
  EXPECT_NEAR(de.alpha[1], 1.3, 0.1);
  EXPECT_NEAR(pl.beta, beta, 0.05 * beta);
  EXPECT_NEAR(pl.alpha[1], 1.3, 0.05);
  EXPECT_THROW(estimate_prior(g, x, 2, {.weight_quantum = 0.0}), Error);
}
