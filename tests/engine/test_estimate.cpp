// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/estimate.hpp>

#include <cstdio>

#include <gtest/gtest.h>

#include <mrf/anneal.hpp>
#include <mrf/energy.hpp>

#include "test_support.hpp"

using namespace mrf;

TEST(EstimateGaussians, MaximumLikelihoodOnGivenLabels) {
  Eigen::MatrixXd y(6, 2);
  y << 1, 2,  //
      3, 2,   //
      2, 5,   //
      10, 0,  //
      12, 1,  //
      11, 2;
  const Labelling x = {0, 0, 0, 1, 1, 1};
  std::vector<std::string> warnings;
  const auto g = estimate_gaussians(y, x, 2, GaussianOptions{1e-9}, warnings);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_TRUE(warnings.empty());
  EXPECT_NEAR(g[0].mean[0], 2.0, 1e-12);
  EXPECT_NEAR(g[0].mean[1], 3.0, 1e-12);
  EXPECT_NEAR(g[1].mean[0], 11.0, 1e-12);
  EXPECT_NEAR(g[1].mean[1], 1.0, 1e-12);
  // Label 0 residuals: (-1,-1), (1,-1), (0,2): Σ = [[2/3, 0], [0, 2]] (ML: divide by 3).
  const double floor = 1e-9 * ((y.rowwise() - y.colwise().mean()).array().square().colwise().sum() / 6.0).mean();
  EXPECT_NEAR(g[0].covariance(0, 0), 2.0 / 3.0 + floor, 1e-12);
  EXPECT_NEAR(g[0].covariance(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(g[0].covariance(1, 1), 2.0 + floor, 1e-12);
}

TEST(EstimateGaussians, FloorKeepsConstantAndEmptyClustersRegular) {
  Eigen::MatrixXd y(4, 1);
  y << 1, 1, 1, 5;
  std::vector<std::string> warnings;
  const auto g = estimate_gaussians(y, {0, 0, 0, 1}, 3, GaussianOptions{}, warnings);
  EXPECT_GT(g[0].covariance(0, 0), 0.0);
  EXPECT_GT(g[1].covariance(0, 0), 0.0);
  EXPECT_EQ(warnings.size(), 1u);  // label 2 is empty
  EXPECT_NE(warnings[0].find("label 2"), std::string::npos);
}

class DerinElliottRecovery : public ::testing::TestWithParam<std::tuple<double, double, int>> {};

TEST_P(DerinElliottRecovery, RecoversBetaWithinTenPercent) {
  const auto [beta, alpha2, C] = GetParam();
  const SiteGraph g = test::torus_grid(240, 240);
  std::vector<double> alpha = {1.0, alpha2};
  if (C == 3) alpha.push_back(1.1);
  const Labelling x = test::sample_prior(g, alpha, beta, 0.0, 17);
  const PriorEstimate est = estimate_prior(g, x, C);
  std::printf("beta %.3f -> %.4f, alpha2 %.3f -> %.4f (%zu equations)\n", beta, est.beta, alpha2, est.alpha[1],
              est.equations);
  EXPECT_FALSE(est.fallback);
  EXPECT_NEAR(est.beta, beta, 0.1 * beta);
  EXPECT_NEAR(est.alpha[1], alpha2, 0.1);
  EXPECT_DOUBLE_EQ(est.alpha[0], 1.0);
}

INSTANTIATE_TEST_SUITE_P(Fields, DerinElliottRecovery,
                         ::testing::Values(std::make_tuple(0.08, 1.3, 2), std::make_tuple(0.12, 0.8, 2),
                                           std::make_tuple(0.1, 1.2, 3)));

TEST(DerinElliott, UniformFieldFallsBackWithAWarning) {
  const SiteGraph g = test::torus_grid(10, 10);
  const PriorEstimate est = estimate_prior(g, Labelling(100, 0), 2);
  EXPECT_TRUE(est.fallback);
  ASSERT_FALSE(est.warnings.empty());
  EXPECT_TRUE(std::isfinite(est.beta));
  EXPECT_DOUBLE_EQ(est.beta, DerinElliottOptions{}.fallback_beta);
  for (double a : est.alpha) EXPECT_TRUE(std::isfinite(a));
}

TEST(DerinElliott, PairCliquesEstimateBeta2) {
  // A 4-neighbour periodic grid: 2-site cliques only.
  const int w = 150;
  std::vector<Pair> pairs;
  for (int j = 0; j < w; ++j)
    for (int i = 0; i < w; ++i) {
      const auto s = static_cast<SiteIndex>(j * w + i);
      pairs.push_back({s, static_cast<SiteIndex>(j * w + (i + 1) % w)});
      pairs.push_back({s, static_cast<SiteIndex>(((j + 1) % w) * w + i)});
    }
  const SiteGraph g(static_cast<std::size_t>(w) * w, pairs, {});
  Model m;
  m.alpha = {1.0, 1.0};
  m.beta2 = 0.2;
  const Energy energy(g, m, Eigen::MatrixXd());
  AnnealOptions o;
  o.t1 = 1.0, o.cooling = 1.0, o.iterations = 300, o.seed = 3, o.update = SiteUpdate::heat_bath;
  Labelling x(g.size());
  for (std::size_t s = 0; s < x.size(); ++s) x[s] = static_cast<Label>(s % 2);
  const PriorEstimate est = estimate_prior(g, anneal(energy, x, o).labels, 2);
  EXPECT_DOUBLE_EQ(est.beta, 0.0);
  EXPECT_NEAR(est.beta2, 0.2, 0.02);
}
