// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of mrf/marginals.hpp and of the decision of mrf::label: the sampled
// marginals against exact ones by enumeration, their independence of the
// thread count, and the MPM labelling.

#include <mrf/marginals.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include <mrf/error.hpp>
#include <mrf/grid_graph.hpp>
#include <mrf/label.hpp>

#include "test_support.hpp"

using namespace mrf;

namespace {

// 7 sites with both kinds of clique: a chain of triangles and three pairs
// across it; weighted: every clique with a weight of its own.
SiteGraph tiny_graph(bool weighted) {
  std::vector<Pair> pairs{{0, 6}, {2, 4}, {1, 5}};
  std::vector<Triple> triples{{0, 1, 2}, {1, 2, 3}, {3, 4, 5}, {4, 5, 6}};
  if (!weighted) return SiteGraph(7, pairs, triples);
  return SiteGraph(7, pairs, {0.5, 1.7, 1.2}, triples, {1.4, 0.3, 2.0, 0.8});
}

// C labels with means 0, 1, ..., variance 0.7 and α_l = 0.1·l; observations
// between the means, so that the unary terms leave most sites unsure and the
// cliques decide.
Model tiny_model(int C, double beta, double beta2) {
  Model m;
  m.beta = beta;
  m.beta2 = beta2;
  for (int l = 0; l < C; ++l) {
    m.alpha.push_back(0.1 * l);
    m.gaussians.push_back({Eigen::VectorXd::Constant(1, l), Eigen::MatrixXd::Constant(1, 1, 0.7)});
  }
  return m;
}

Eigen::MatrixXd tiny_observations(int C) {
  Eigen::MatrixXd y(7, 1);
  const double top = std::max(1, C - 1);
  y << 0.1 * top, 0.45 * top, 0.3 * top, 0.8 * top, 0.55 * top, 0.95 * top, 0.6 * top;
  return y;
}

// P(x_s = l | y) by summing exp(−U) over all C^n labellings.
std::vector<double> exact_marginals(const Energy& e) {
  const std::size_t n = e.graph().size();
  const int C = e.labels();
  std::size_t states = 1;
  for (std::size_t s = 0; s < n; ++s) states *= static_cast<std::size_t>(C);
  Labelling x(n);
  std::vector<double> energies(states);
  double lowest = INFINITY;
  for (std::size_t code = 0; code < states; ++code) {
    std::size_t c = code;
    for (std::size_t s = 0; s < n; ++s) x[s] = static_cast<Label>(c % C), c /= C;
    energies[code] = e.total(x);
    lowest = std::min(lowest, energies[code]);
  }
  std::vector<double> p(n * C, 0.0);
  double z = 0.0;
  for (std::size_t code = 0; code < states; ++code) {
    const double w = std::exp(-(energies[code] - lowest));
    z += w;
    std::size_t c = code;
    for (std::size_t s = 0; s < n; ++s) p[s * C + c % C] += w, c /= C;
  }
  for (double& v : p) v /= z;
  return p;
}

Labelling brute_force_minimum(const Energy& e) { return test::brute_force(e).labels; }

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// 40,000 counted sweeps: each estimate is a mean of 40,000 conditional
// probabilities in [0, 1], whose standard deviation is at most
// 1 / (2·√40000) = 0.0025 for independent sweeps (and no more than the
// count of the drawn label would have). On these weakly coupled 7-site models
// successive sweeps are correlated only slightly; the tolerance 0.015 is six
// such deviations, far below the differences a wrong temperature, a wrong β
// or a missed clique makes (the prior alone moves the marginals by > 0.05:
// PriorMatters).
constexpr int samples = 40000;
constexpr double tolerance = 0.015;

MarginalOptions sampler(std::uint64_t seed) {
  MarginalOptions o;
  o.burn_in = 50;
  o.samples = samples;
  o.seed = seed;
  return o;
}

}  // namespace

class ExactMarginals : public ::testing::TestWithParam<std::tuple<int, bool>> {};

TEST_P(ExactMarginals, SampledMatchEnumeration) {
  const auto [C, weighted] = GetParam();
  const SiteGraph graph = tiny_graph(weighted);
  const Energy e(graph, tiny_model(C, 0.35, 0.3), tiny_observations(C));
  const std::vector<double> exact = exact_marginals(e);
  const Marginals m = estimate_marginals(e, brute_force_minimum(e), sampler(11));
  ASSERT_EQ(m.labels, C);
  ASSERT_EQ(m.p.size(), exact.size());
  EXPECT_EQ(m.sweeps, 50 + samples);
  EXPECT_EQ(m.samples, samples);
  EXPECT_LE(max_difference(m.p, exact), tolerance);
  for (std::size_t s = 0; s < graph.size(); ++s) {
    double row = 0.0;
    for (int l = 0; l < C; ++l) row += m.at(static_cast<SiteIndex>(s), static_cast<Label>(l));
    EXPECT_NEAR(row, 1.0, 1e-9);
  }
}

// A negative β (neighbours prefer different labels) samples just as well.
TEST_P(ExactMarginals, SampledMatchEnumerationWithNegativeBeta) {
  const auto [C, weighted] = GetParam();
  const SiteGraph graph = tiny_graph(weighted);
  const Energy e(graph, tiny_model(C, -0.2, 0.25), tiny_observations(C));
  const Marginals m = estimate_marginals(e, Labelling(7, 0), sampler(12));
  EXPECT_LE(max_difference(m.p, exact_marginals(e)), tolerance);
}

INSTANTIATE_TEST_SUITE_P(EveryCUpTo4, ExactMarginals,
                         ::testing::Combine(::testing::Values(1, 2, 3, 4), ::testing::Bool()));

// The tiny models are not decided by their unary terms alone: without the
// cliques the exact marginals move by more than the tolerance many times over.
TEST(Marginals, PriorMatters) {
  for (int C : {2, 3, 4})
    for (bool weighted : {false, true}) {
      const SiteGraph graph = tiny_graph(weighted);
      const Energy with(graph, tiny_model(C, 0.35, 0.3), tiny_observations(C));
      const Energy without(graph, tiny_model(C, 0.0, 0.0), tiny_observations(C));
      EXPECT_GT(max_difference(exact_marginals(with), exact_marginals(without)), 0.05) << C << " " << weighted;
    }
}

TEST(Marginals, MpmIsTheArgmaxOfTheExactMarginalsAndDiffersFromMap) {
  const SiteGraph graph = tiny_graph(false);
  // Observations for which the MAP labelling is all 1 while the marginals of
  // sites 3, 4 and 6 favour 0, 0 and 2.
  Eigen::MatrixXd y(7, 1);
  y << 1.05, 0.72, 0.97, -0.22, -0.19, 1.53, 2.26;
  const Energy e(graph, tiny_model(3, 0.2, 0.2), y);
  const std::vector<double> exact = exact_marginals(e);
  const Labelling map = brute_force_minimum(e);
  const Marginals m = estimate_marginals(e, map, sampler(3));
  const Labelling mpm = mpm_labels(m);
  ASSERT_EQ(mpm.size(), 7u);
  for (std::size_t s = 0; s < 7; ++s) {
    const double* row = exact.data() + s * 3;
    const auto top = static_cast<Label>(std::max_element(row, row + 3) - row);
    // The exact maximum leads the runner-up by more than twice the tolerance,
    // so the sampled argmax must find it.
    std::vector<double> sorted(row, row + 3);
    std::sort(sorted.rbegin(), sorted.rend());
    ASSERT_GT(sorted[0] - sorted[1], 2 * tolerance) << "site " << s;
    EXPECT_EQ(mpm[s], top) << "site " << s;
  }
  // The model is one where the two decisions differ, so the test tells them apart.
  EXPECT_NE(mpm, map);
}

TEST(Marginals, ConfidenceIsTheMarginalOfTheGivenLabel) {
  const SiteGraph graph = tiny_graph(true);
  const Energy e(graph, tiny_model(3, 0.35, 0.3), tiny_observations(3));
  const Marginals m = estimate_marginals(e, Labelling(7, 1), sampler(5));
  Labelling labels{0, 1, 2, 0, 1, 2, 0};
  const std::vector<double> c = label_confidence(m, labels);
  ASSERT_EQ(c.size(), 7u);
  for (std::size_t s = 0; s < 7; ++s) {
    EXPECT_EQ(c[s], m.at(static_cast<SiteIndex>(s), labels[s]));
    EXPECT_GE(c[s], 0.0);
    EXPECT_LE(c[s], 1.0);
  }
  EXPECT_THROW(label_confidence(m, Labelling(6, 0)), Error);
  labels[2] = 3;
  EXPECT_THROW(label_confidence(m, labels), Error);
}

TEST(Marginals, BadOptionsAndLabelsThrow) {
  const SiteGraph graph = tiny_graph(false);
  const Energy e(graph, tiny_model(2, 0.3, 0.3), tiny_observations(2));
  MarginalOptions o;
  o.samples = 0;
  EXPECT_THROW(estimate_marginals(e, Labelling(7, 0), o), Error);
  o = {};
  o.burn_in = -1;
  EXPECT_THROW(estimate_marginals(e, Labelling(7, 0), o), Error);
  EXPECT_THROW(estimate_marginals(e, Labelling(7, 2), {}), Error);
  EXPECT_THROW(estimate_marginals(e, Labelling(5, 0), {}), Error);
}

TEST(Marginals, CallbackOncePerSweepAndStops) {
  const SiteGraph graph = tiny_graph(false);
  const Energy e(graph, tiny_model(2, 0.3, 0.3), tiny_observations(2));
  MarginalOptions o;
  o.burn_in = 3;
  o.samples = 10;
  int calls = 0;
  o.on_sweep = [&](const SweepInfo& i) {
    ++calls;
    EXPECT_EQ(i.sweep, calls);
    EXPECT_EQ(i.sweeps, 13);
    EXPECT_EQ(i.temperature, 1.0);
    return i.sweep < 7;
  };
  const Marginals m = estimate_marginals(e, Labelling(7, 0), o);
  EXPECT_EQ(calls, 7);
  EXPECT_TRUE(m.stopped);
  EXPECT_EQ(m.sweeps, 7);
  EXPECT_EQ(m.samples, 4);
}

// Large enough graphs that two threads share every colour class: the same
// marginals, bit for bit, on 1 and 2 threads (and 0 = all cores); another
// seed gives others.
TEST(Marginals, SameForAnyThreadCountAndSeedMatters) {
  const SiteGraph triangles = test::torus_grid(240, 200);
  const SiteGraph grid = grid_site_graph(240, 200);
  const std::size_t n = triangles.size();
  std::vector<double> pair_weights(grid.pairs().size());
  for (std::size_t i = 0; i < pair_weights.size(); ++i) pair_weights[i] = 0.5 + static_cast<double>(i % 7) / 4.0;
  const SiteGraph weighted = grid.with_weights(pair_weights, {});
  Eigen::MatrixXd y(static_cast<Eigen::Index>(n), 1);
  test::Normal normal(9);
  for (std::size_t s = 0; s < n; ++s) y(static_cast<Eigen::Index>(s), 0) = static_cast<double>((s % 240) * 3 / 240) + normal();
  for (const SiteGraph* g : {&triangles, &grid, &weighted}) {
    const Energy e(*g, tiny_model(3, 0.4, 0.4), y);
    const Labelling start(n, 0);
    MarginalOptions o;
    o.burn_in = 2;
    o.samples = 4;
    o.seed = 21;
    o.threads = 1;
    const Marginals one = estimate_marginals(e, start, o);
    o.threads = 2;
    const Marginals two = estimate_marginals(e, start, o);
    o.threads = 0;
    const Marginals all = estimate_marginals(e, start, o);
    EXPECT_EQ(one.p, two.p);
    EXPECT_EQ(one.p, all.p);
    o.seed = 22;
    const Marginals other = estimate_marginals(e, start, o);
    EXPECT_NE(one.p, other.p);
    EXPECT_GT(max_difference(one.p, other.p), 0.01);
  }
}

// The pipeline's decision: MPM labels are the argmax of the marginals it
// reports, the confidence is the marginal of each final label, and the MAP
// decision with confidence returns the labels of the MAP decision without.
TEST(LabelDecision, MpmAndConfidenceInThePipeline) {
  const int w = 60, h = 40;
  const SiteGraph graph = test::torus_grid(w, h);
  const std::size_t n = graph.size();
  Eigen::MatrixXd y(static_cast<Eigen::Index>(n), 1);
  test::Normal normal(4);
  for (std::size_t s = 0; s < n; ++s) y(static_cast<Eigen::Index>(s), 0) = ((s % w) < w / 2 ? 0.0 : 1.0) + normal();
  LabelOptions o;
  o.labels = 2;
  o.seed = 8;
  o.optimizer.schedule.threads = 1;
  const LabelResult plain = label(graph, y, o);
  EXPECT_TRUE(plain.confidence.empty());
  EXPECT_TRUE(plain.marginals.p.empty());
  EXPECT_EQ(plain.decision, Decision::map);

  o.confidence = true;
  const LabelResult map = label(graph, y, o);
  EXPECT_EQ(map.labels, plain.labels);
  EXPECT_EQ(map.final_energy, plain.final_energy);
  EXPECT_EQ(map.map_energy, plain.final_energy);
  ASSERT_EQ(map.confidence.size(), n);
  ASSERT_EQ(map.marginals.p.size(), 2 * n);
  EXPECT_EQ(map.marginals.samples, o.marginals.samples);
  for (std::size_t s = 0; s < n; ++s) {
    EXPECT_EQ(map.confidence[s], map.marginals.at(static_cast<SiteIndex>(s), map.labels[s]));
    EXPECT_GE(map.confidence[s], 0.0);
    EXPECT_LE(map.confidence[s], 1.0);
  }

  o.confidence = false;
  o.decision = Decision::mpm;
  std::vector<std::string> stages;
  o.on_stage = [&](std::string_view s) { stages.emplace_back(s); };
  const LabelResult mpm = label(graph, y, o);
  EXPECT_EQ(stages.back(), "marginals");
  EXPECT_EQ(mpm.decision, Decision::mpm);
  EXPECT_EQ(mpm.marginals.p, map.marginals.p);  // the same chain from the same MAP labelling
  EXPECT_EQ(mpm.labels, mpm_labels(mpm.marginals));
  EXPECT_EQ(mpm.map_energy, plain.final_energy);
  EXPECT_GE(mpm.final_energy, mpm.map_energy);
  std::size_t changed = 0;
  for (std::size_t s = 0; s < n; ++s) changed += mpm.labels[s] != plain.labels[s];
  EXPECT_EQ(mpm.mpm_changes, changed);
  EXPECT_GT(changed, 0u);
  for (std::size_t s = 0; s < n; ++s) EXPECT_GE(mpm.confidence[s], 0.5);  // the argmax of two labels

  // The marginals are those of β / beta_scale, or of the raised β on request.
  o.estimation.spatial_beta_scale = 1.5;
  const LabelResult scaled = label(graph, y, o);
  EXPECT_GE(scaled.beta_scale, 1.5);
  EXPECT_DOUBLE_EQ(scaled.marginal_beta * scaled.beta_scale, scaled.model.beta);
  o.marginal_beta_unscaled = false;
  const LabelResult raised = label(graph, y, o);
  EXPECT_EQ(raised.marginal_beta, raised.model.beta);
  EXPECT_NE(raised.marginals.p, scaled.marginals.p);

  o.marginals.samples = 0;
  EXPECT_THROW(label(graph, y, o), Error);
}
