// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/label.hpp>

#include <algorithm>
#include <cstdio>
#include <numeric>

#include <gtest/gtest.h>

#include <mrf/error.hpp>

#include "test_support.hpp"

using namespace mrf;

namespace {

}  // namespace

class PlantedPartition : public ::testing::TestWithParam<int> {};

// Spatially coherent regions (vertical bands of a 120 x 120 torus mesh),
// attribute = region mean + Gaussian noise with Δμ/σ = 1.
TEST_P(PlantedPartition, MrfIsFarMoreAccurateThanKMeans) {
  const int C = GetParam(), w = 120;
  const SiteGraph g = test::torus_grid(w, w);
  Labelling truth(g.size());
  for (std::size_t s = 0; s < g.size(); ++s) truth[s] = static_cast<Label>((s % w) * C / w);
  std::vector<double> means;
  for (int l = 0; l < C; ++l) means.push_back(static_cast<double>(l));
  const Eigen::MatrixXd y = test::planted_observations(truth, means, 1.0, 2024);
  LabelOptions o = test::paper_nll_options();
  o.labels = C;
  o.seed = 1;
  const LabelResult r = label(g, y, o);
  const double acc_kmeans = test::best_match_accuracy(r.kmeans_labels, truth, C);
  const double acc_mrf = test::best_match_accuracy(r.labels, truth, C);
  std::printf("planted C=%d, dmu/sigma=1: k-means accuracy %.4f, MRF accuracy %.4f (beta %.3f, alpha", C,
              acc_kmeans, acc_mrf, r.model.beta);
  for (double a : r.model.alpha) std::printf(" %.3f", a);
  std::printf(", %zu equations)\n", r.prior.equations);
  o.estimation.strategy = Estimation::ice;
  const LabelResult ice = label(g, y, o);
  const double acc_ice = test::best_match_accuracy(ice.labels, truth, C);
  std::printf("  with ICE estimation: accuracy %.4f after %d labellings\n", acc_ice, ice.estimation_iterations);
  EXPECT_GE(ice.estimation_iterations, 2);
  EXPECT_GT(acc_ice, acc_kmeans + 0.2);
  EXPECT_LT(acc_kmeans, 0.75);
  // The paper's schedule ends warm (T = 0.9), so some noise remains; three
  // bands of means 0, 1, 2 put every label next to a confusable one.
  EXPECT_GT(acc_mrf, C == 2 ? 0.95 : 0.8);
  EXPECT_GT(acc_mrf - acc_kmeans, 0.2);
  EXPECT_LT(r.final_energy, r.kmeans_energy);
  ASSERT_EQ(r.trace.size(), 50u);
  EXPECT_EQ(std::accumulate(r.label_counts.begin(), r.label_counts.end(), std::size_t{0}), g.size());
}

INSTANTIATE_TEST_SUITE_P(Labels, PlantedPartition, ::testing::Values(2, 3));

TEST(Label, SameSeedSameOutputAndOverridesApply) {
  const SiteGraph g = test::torus_grid(40, 40);
  Labelling truth(g.size());
  for (std::size_t s = 0; s < g.size(); ++s) truth[s] = static_cast<Label>((s / 40) < 20);
  const Eigen::MatrixXd y = test::planted_observations(truth, {0.0, 2.0}, 1.0, 8);
  LabelOptions o = test::paper_nll_options();
  o.labels = 2;
  o.seed = 5;
  const LabelResult a = label(g, y, o), b = label(g, y, o);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.trace, b.trace);
  o.estimation.beta = 0.25;
  o.estimation.alpha = std::vector<double>{0.0, 0.5};
  std::vector<std::string> stages;
  o.on_stage = [&](std::string_view s) { stages.emplace_back(s); };
  const LabelResult c = label(g, y, o);
  EXPECT_DOUBLE_EQ(c.model.beta, 0.25);
  EXPECT_DOUBLE_EQ(c.model.alpha[1], 0.5);
  EXPECT_EQ(stages, (std::vector<std::string>{"kmeans", "filter", "estimate", "anneal"}));
  // The optimizer's stage is named after the method that runs, `auto` resolved.
  stages.clear();
  o.optimizer.method = Optimizer::automatic;
  label(g, y, o);
  EXPECT_EQ(stages, (std::vector<std::string>{"kmeans", "filter", "estimate", "exact"}));
}

TEST(Label, RejectsBadInput) {
  const SiteGraph g = test::torus_grid(4, 4);
  Eigen::MatrixXd y = Eigen::MatrixXd::Random(16, 1);
  LabelOptions o = test::paper_nll_options();
  o.labels = 0;
  EXPECT_THROW(label(g, y, o), Error);
  o.labels = 17;
  EXPECT_THROW(label(g, y, o), Error);
  o.labels = 2;
  EXPECT_THROW(label(g, Eigen::MatrixXd::Random(15, 1), o), Error);
  y(3, 0) = std::nan("");
  EXPECT_THROW(label(g, y, o), Error);
}

// Sites without any clique have no prior: the result is the per-site
// classification, and the report must say so rather than look like an MRF run.
TEST(Label, GraphWithoutCliquesWarns) {
  const SiteGraph none(40, {}, {});
  Labelling truth(40);
  for (std::size_t s = 0; s < 40; ++s) truth[s] = static_cast<Label>(s % 2);
  const Eigen::MatrixXd y = test::planted_observations(truth, {0.0, 4.0}, 0.5, 3);
  for (const Estimation e : {Estimation::paper, Estimation::automatic}) {
    LabelOptions o = test::paper_nll_options();
    o.labels = 2;
    o.estimation.strategy = e;
    const LabelResult r = label(none, y, o);
    bool warned = false;
    for (const std::string& w : r.warnings) warned |= w.find("no cliques") != std::string::npos;
    EXPECT_TRUE(warned) << to_string(e);
    EXPECT_GT(test::best_match_accuracy(r.labels, truth, 2), 0.95);
  }
  // A graph with cliques gets no such warning.
  LabelOptions o = test::paper_nll_options();
  o.labels = 2;
  const Eigen::MatrixXd y64 = test::planted_observations(Labelling(64, 0), {0.0}, 1.0, 1);
  for (const std::string& w : label(test::torus_grid(8, 8), y64, o).warnings)
    EXPECT_EQ(w.find("no cliques"), std::string::npos) << w;
}

TEST(Label, SameResultOnAnyNumberOfThreads) {
  // Large enough for every stage that can split its work between threads to
  // do so (k-means, the filter in chunks of sites, the sweeps).
  const SiteGraph g = test::torus_grid(320, 220);
  Labelling truth(g.size());
  for (std::size_t s = 0; s < g.size(); ++s) truth[s] = static_cast<Label>((s % 320) / 110);
  const Eigen::MatrixXd y = test::planted_observations(truth, {0.0, 1.0, 2.0}, 0.8, 21);
  LabelOptions o = test::paper_nll_options();
  o.labels = 3;
  o.seed = 9;
  o.optimizer.schedule.iterations = 10;
  o.optimizer.schedule.threads = 1;
  const LabelResult one = label(g, y, o);
  for (int threads : {2, 0}) {
    o.optimizer.schedule.threads = threads;
    const SiteGraph fresh = test::torus_grid(320, 220);  // its colour classes not yet computed
    const LabelResult many = label(fresh, y, o);
    EXPECT_EQ(many.filtered_labels, one.filtered_labels) << threads;
    EXPECT_EQ(many.labels, one.labels) << threads;
    EXPECT_EQ(many.trace, one.trace) << threads;
    EXPECT_EQ(many.model.beta, one.model.beta) << threads;
  }
}
