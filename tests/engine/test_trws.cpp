// SPDX-License-Identifier: GPL-3.0-or-later
// TRW-S: its bound against the brute-force optimum and random labellings on
// tiny models, exactness on chains, and the certificate of mrf::label.
#include <mrf/trws.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include <mrf/error.hpp>
#include <mrf/label.hpp>
#include <mrf/optimize.hpp>
#include <mrf/random.hpp>

#include "test_support.hpp"

using namespace mrf;

namespace {

using test::brute_force_minimum;
using TinyModel = test::RandomModel;

TinyModel tiny_model(std::uint64_t seed, int n, int C, double sign, bool weighted) {
  return test::random_model(seed, n, C, weighted, sign);
}

// The bound of the unreparametrised energy: every term at its own minimum,
// Σ_s min_l θ_s(l) + Σ_{s<t} min(0, −w_st). Any tree bound is at least this.
double term_minimum_bound(const Energy& e) {
  double bound = 0.0;
  const SiteGraph& g = e.graph();
  for (SiteIndex s = 0; s < g.size(); ++s) {
    const double* u = e.unary_row(s);
    bound += *std::min_element(u, u + e.labels());
  }
  const auto cliques = g.neighbour_cliques();
  const auto weights = g.neighbour_weights();
  for (SiteIndex s = 0; s < g.size(); ++s)
    for (std::uint32_t k = g.neighbour_offsets()[s]; k < g.neighbour_offsets()[s + 1]; ++k) {
      if (g.neighbour_sites()[k] < s) continue;
      const double t3 = g.weighted() ? weights[k].triples : cliques[k].triples;
      const double t2 = g.weighted() ? weights[k].pairs : cliques[k].pairs;
      bound += std::min(0.0, -2.0 * (e.beta() * t3 + e.beta2() * t2));
    }
  return bound;
}

double tolerance(double value) { return 1e-9 * std::max(1.0, std::abs(value)); }

// Adds C labels to model, each with a random α and a Gaussian of mean l and
// variance 0.5, and returns n observations drawn uniformly from [0, C).
Eigen::MatrixXd add_random_labels(Model& model, int n, int C, SplitMix64& rng) {
  Eigen::MatrixXd y(n, 1);
  for (int l = 0; l < C; ++l) {
    model.alpha.push_back(rng.uniform());
    model.gaussians.push_back({Eigen::VectorXd::Constant(1, l), Eigen::MatrixXd::Constant(1, 1, 0.5)});
  }
  for (int s = 0; s < n; ++s) y(s, 0) = C * rng.uniform();
  return y;
}

}  // namespace

// (C, sign of β, weighted)
class TrwsBound : public ::testing::TestWithParam<std::tuple<int, double, bool>> {};

TEST_P(TrwsBound, NeverAboveTheOptimumOrAnyLabelling) {
  const auto [C, sign, weighted] = GetParam();
  const int n = C == 5 ? 6 : C == 4 ? 7 : 8;  // at most 5^6, 4^7 or 3^8 labellings to enumerate
  int tight = 0;
  for (std::uint64_t seed = 1; seed <= 15; ++seed) {
    const TinyModel m = tiny_model(seed * 104729 + static_cast<std::uint64_t>(C), n, C, sign, weighted);
    const Energy e(m.graph, m.model, m.y);
    const double optimum = brute_force_minimum(e);
    const TrwsResult r = trws(e);
    const std::string what = "C " + std::to_string(C) + " seed " + std::to_string(seed);
    ASSERT_EQ(r.labels.size(), static_cast<std::size_t>(n)) << what;
    ASSERT_DOUBLE_EQ(r.energy, e.total(r.labels)) << what;
    EXPECT_LE(r.lower_bound, optimum + tolerance(optimum)) << what;
    EXPECT_GE(r.energy, optimum - tolerance(optimum)) << what;
    EXPECT_GE(r.lower_bound, term_minimum_bound(e) - tolerance(optimum)) << what;
    ASSERT_EQ(r.bound_trace.size(), static_cast<std::size_t>(r.iterations)) << what;
    for (double b : r.bound_trace) EXPECT_LE(b, optimum + tolerance(optimum)) << what;
    // Any labelling is above the bound.
    SplitMix64 rng(seed);
    Labelling x(static_cast<std::size_t>(n));
    for (int trial = 0; trial < 50; ++trial) {
      for (Label& l : x) l = static_cast<Label>(rng.next() % static_cast<std::uint64_t>(C));
      EXPECT_LE(r.lower_bound, e.total(x) + tolerance(optimum)) << what;
    }
    tight += r.lower_bound >= optimum - 1e-6 * std::max(1.0, std::abs(optimum));
  }
  if (C == 1) EXPECT_EQ(tight, 15);  // one labelling: the bound is its energy
  // Two labels with β, β₂ ≥ 0 are submodular: the LP relaxation is tight and
  // TRW-S reaches it (Kolmogorov & Wainwright 2005).
  if (C == 2 && sign > 0) EXPECT_EQ(tight, 15);
  std::printf("C %d, beta %s, %s: bound tight on %d of 15 models\n", C, sign > 0 ? "> 0" : "< 0",
              weighted ? "weighted" : "unweighted", tight);
}

INSTANTIATE_TEST_SUITE_P(TinyModels, TrwsBound,
                         ::testing::Combine(::testing::Values(1, 2, 3, 4, 5), ::testing::Values(1.0, -1.0),
                                            ::testing::Bool()));

// A chain in site order is one monotonic chain: TRW-S is dynamic programming
// on it, so the bound is the minimum and the labelling reaches it.
TEST(Trws, ExactOnAChain) {
  for (int C : {2, 3, 5})
    for (double sign : {1.0, -1.0})
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        constexpr int n = 8;
        std::vector<Pair> pairs;
        for (SiteIndex s = 0; s + 1 < n; ++s) pairs.push_back({s, s + 1});
        SplitMix64 rng(seed * 31 + static_cast<std::uint64_t>(C));
        std::vector<double> w(pairs.size());
        for (double& v : w) v = 0.2 + 2.0 * rng.uniform();
        const SiteGraph g = SiteGraph(n, pairs, {}).with_weights(w, {});
        Model model;
        model.beta2 = sign * (0.3 + rng.uniform());
        const Eigen::MatrixXd y = add_random_labels(model, n, C, rng);
        const Energy e(g, model, y);
        const double optimum = brute_force_minimum(e);
        const TrwsResult r = trws(e);
        const std::string what = "C " + std::to_string(C) + " seed " + std::to_string(seed);
        EXPECT_NEAR(r.lower_bound, optimum, tolerance(optimum)) << what;
        EXPECT_NEAR(r.energy, optimum, tolerance(optimum)) << what;
        EXPECT_LE(r.iterations, 3) << what;  // the gap closes after the labels of the second pass
      }
}

// A path whose sites are numbered out of order along it: the chains follow the
// path (breadth first from one end), so one chain covers it and the run is exact
// at once, as on a path numbered in order; chains in index order would cut it
// into pieces.
TEST(Trws, ExactOnAPathNumberedOutOfOrder) {
  constexpr int n = 9;
  const std::vector<SiteIndex> along = {4, 7, 0, 8, 2, 6, 1, 3, 5};  // the sites from one end to the other
  for (int C : {3, 4})
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      std::vector<Pair> pairs;
      for (int k = 0; k + 1 < n; ++k) pairs.push_back({std::min(along[k], along[k + 1]), std::max(along[k], along[k + 1])});
      SplitMix64 rng(seed * 17 + static_cast<std::uint64_t>(C));
      std::vector<double> w(pairs.size());
      for (double& v : w) v = 0.2 + 2.0 * rng.uniform();
      const SiteGraph g = SiteGraph(n, pairs, {}).with_weights(w, {});
      Model model;
      model.beta2 = 0.5 + rng.uniform();
      const Eigen::MatrixXd y = add_random_labels(model, n, C, rng);
      const Energy e(g, model, y);
      const double optimum = brute_force_minimum(e);
      const TrwsResult r = trws(e, {.max_iterations = 1, .tolerance = 0.0});
      const std::string what = "C " + std::to_string(C) + " seed " + std::to_string(seed);
      EXPECT_NEAR(r.lower_bound, optimum, tolerance(optimum)) << what;  // one pass is exact DP
    }
}

// Given the energy of a labelling to certify, TRW-S's own lower labellings do
// not stop the run: it goes on (here until the bound stalls) and the bound
// stays ≤ the optimum.
TEST(Trws, UpperBoundIsWhatIsCertified) {
  constexpr int n = 8;
  std::vector<Pair> pairs;
  for (SiteIndex s = 0; s + 1 < n; ++s) pairs.push_back({s, s + 1});
  const SiteGraph g(n, pairs, {});
  SplitMix64 rng(5);
  Model model;
  model.beta2 = 0.7;
  const Eigen::MatrixXd y = add_random_labels(model, n, 3, rng);
  const Energy e(g, model, y);
  const double optimum = brute_force_minimum(e);
  // Alone, the run certifies its own (optimal) labelling at once.
  const TrwsResult own = trws(e);
  EXPECT_LE(own.iterations, 3);
  EXPECT_NEAR(own.energy, optimum, tolerance(optimum));
  // A labelling 1.0 above the optimum can never be certified within 1e-4 · n.
  TrwsOptions o;
  o.upper_bound = optimum + 1.0;
  const TrwsResult given = trws(e, o);
  EXPECT_GT(given.iterations, o.stall_iterations);
  EXPECT_LT(given.iterations, o.max_iterations);
  EXPECT_NEAR(given.lower_bound, optimum, tolerance(optimum));
  EXPECT_NEAR(given.energy, optimum, tolerance(optimum));
}

// Without pair terms (β = β₂ = 0) the sites are independent: the minimum at once.
TEST(Trws, IndependentSitesAndOneLabel) {
  for (int C : {1, 3}) {
    TinyModel m = tiny_model(7, 6, C, 1.0, false);
    m.model.beta = m.model.beta2 = 0.0;
    const Energy e(m.graph, m.model, m.y);
    const TrwsResult r = trws(e);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_DOUBLE_EQ(r.energy, brute_force_minimum(e));
    EXPECT_DOUBLE_EQ(r.lower_bound, r.energy);
  }
}

TEST(Trws, OptionsAndStopping) {
  // β < 0: frustrated, so that the gap does not close and the run goes on.
  const TinyModel m = tiny_model(11, 8, 3, -1.0, true);
  const Energy e(m.graph, m.model, m.y);
  EXPECT_THROW(trws(e, {.max_iterations = -1}), Error);
  EXPECT_THROW(trws(e, {.tolerance = -1.0}), Error);
  EXPECT_THROW(trws(e, {.stall_iterations = 0}), Error);
  const TrwsResult none = trws(e, {.max_iterations = 0});
  EXPECT_EQ(none.iterations, 0);
  EXPECT_EQ(none.lower_bound, -INFINITY);
  // The callback sees every iteration and can stop the run.
  int calls = 0;
  const TrwsResult stopped = trws(e, {.tolerance = 0.0, .stall_fraction = 0.0, .on_sweep = [&](const SweepInfo& i) {
                                        EXPECT_EQ(i.sweep, ++calls);
                                        EXPECT_NEAR(i.energy, e.total(*i.labels), 1e-9 * std::abs(i.energy));
                                        return i.sweep < 2;
                                      }});
  EXPECT_TRUE(stopped.stopped);
  EXPECT_EQ(stopped.iterations, 2);
  EXPECT_EQ(calls, 2);
  // The same run twice: the same result.
  const TrwsResult a = trws(e), b = trws(e);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.bound_trace, b.bound_trace);
}

// Through optimize(): the result's energy is recomputed and the bound is kept.
TEST(Trws, ThroughOptimize) {
  EXPECT_EQ(parse_optimizer("trws"), Optimizer::trws);
  EXPECT_EQ(to_string(Optimizer::trws), "trws");
  const TinyModel m = tiny_model(5, 8, 4, -1.0, false);
  const Energy e(m.graph, m.model, m.y);
  const OptimizeResult r = optimize(e, Labelling(8, 0), {.method = Optimizer::trws});
  ASSERT_TRUE(r.lower_bound.has_value());
  EXPECT_DOUBLE_EQ(r.energy, e.total(r.labels));
  EXPECT_LE(*r.lower_bound, brute_force_minimum(e) + 1e-9);
  EXPECT_LE(r.energy, r.start_energy);
}

// mrf::label with certify, C = 3 on a planted grid: a bound at most the final
// energy, gaps from it, and the same labels as without certify.
TEST(Trws, LabelCertifiesAnyC) {
  const int w = 40;
  const SiteGraph g = test::torus_grid(w, w);
  for (int C : {3, 4}) {
    Labelling truth(g.size());
    for (std::size_t s = 0; s < g.size(); ++s) truth[s] = static_cast<Label>((s % w) * C / w);
    std::vector<double> means;
    for (int l = 0; l < C; ++l) means.push_back(1.2 * l);
    const Eigen::MatrixXd y = test::planted_observations(truth, means, 1.0, 17);
    LabelOptions o;
    o.labels = C;
    o.optimizer.schedule.threads = 1;
    const LabelResult plain = label(g, y, o);
    EXPECT_FALSE(plain.lower_bound.has_value());
    o.certify = true;
    const LabelResult r = label(g, y, o);
    EXPECT_EQ(r.labels, plain.labels);
    ASSERT_TRUE(r.lower_bound && r.gap && r.gap_per_site && r.certify_energy);
    EXPECT_FALSE(r.optimum.has_value());
    EXPECT_LE(*r.lower_bound, r.final_energy);
    EXPECT_DOUBLE_EQ(*r.gap, (r.final_energy - *r.lower_bound) / std::abs(r.final_energy));
    EXPECT_DOUBLE_EQ(*r.gap_per_site, (r.final_energy - *r.lower_bound) / static_cast<double>(g.size()));
    // A certificate to the tolerance on a clean planted case: 0.1 % of |U|, or 10⁻³ per site where |U| < n.
    EXPECT_LE(r.final_energy - *r.lower_bound,
              o.certify_tolerance * std::max(std::abs(r.final_energy), static_cast<double>(g.size())))
        << "C " << C << ", gap " << *r.gap;
    // The bound is one of the model kept: no labelling of it goes below.
    const Energy e(g, r.model, y);
    EXPECT_LE(*r.lower_bound, e.total(truth));
    EXPECT_LE(*r.lower_bound, e.total(r.kmeans_labels));
  }
  // C = 2: the exact minimum is the bound.
  Labelling truth(g.size());
  for (std::size_t s = 0; s < g.size(); ++s) truth[s] = static_cast<Label>((s % w) * 2 / w);
  LabelOptions o;
  o.labels = 2;
  o.certify = true;
  o.optimizer.schedule.threads = 1;
  const LabelResult r = label(g, test::planted_observations(truth, {0.0, 1.0}, 1.0, 3), o);
  ASSERT_TRUE(r.optimum && r.lower_bound);
  EXPECT_EQ(*r.lower_bound, *r.optimum);
  EXPECT_FALSE(r.certify_energy.has_value());
}
