// SPDX-License-Identifier: GPL-3.0-or-later
// Gaussian-mixture EM (mrf::fit_mixture): recovery of known mixtures.

#include <mrf/mixture.hpp>

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include <mrf/error.hpp>
#include <mrf/kmeans.hpp>

#include "test_support.hpp"

using namespace mrf;

namespace {

struct Drawn {
  Eigen::MatrixXd y;
  Labelling truth;
};

// n draws from Σ_l w_l N(mean_l, sd_l²), component chosen by a uniform draw.
Drawn draw_1d(std::size_t n, const std::vector<double>& w, const std::vector<double>& mean,
              const std::vector<double>& sd, std::uint64_t seed) {
  SplitMix64 pick(seed);
  test::Normal normal(seed + 1);
  Drawn d{Eigen::MatrixXd(static_cast<Eigen::Index>(n), 1), Labelling(n)};
  for (std::size_t s = 0; s < n; ++s) {
    double u = pick.uniform();
    std::size_t l = 0;
    while (l + 1 < w.size() && u >= w[l]) u -= w[l], ++l;
    d.truth[s] = static_cast<Label>(l);
    d.y(static_cast<Eigen::Index>(s), 0) = mean[l] + sd[l] * normal();
  }
  return d;
}

}  // namespace

TEST(Mixture, RecoversAnOverlappingThreeComponentMixture) {
  const std::vector<double> w = {0.5, 0.3, 0.2}, mean = {-2.0, 0.5, 3.0}, sd = {1.0, 0.6, 1.5};
  const Drawn d = draw_1d(40000, w, mean, sd, 11);
  MixtureOptions o;
  o.seed = 4;
  const MixtureResult r = fit_mixture(d.y, 3, o);
  ASSERT_EQ(r.gaussians.size(), 3u);
  ASSERT_EQ(r.weights.size(), 3u);
  std::printf("EM after %d iterations: ", r.iterations);
  for (int l = 0; l < 3; ++l)
    std::printf("(w %.3f, mu %.3f, sd %.3f) ", r.weights[l], r.gaussians[l].mean[0],
                std::sqrt(r.gaussians[l].covariance(0, 0)));
  std::printf("\n");
  EXPECT_TRUE(r.converged);
  double wsum = 0.0;
  for (int l = 0; l < 3; ++l) {
    wsum += r.weights[l];
    EXPECT_NEAR(r.weights[l], w[l], 0.02) << l;
    EXPECT_NEAR(r.gaussians[l].mean[0], mean[l], 0.08 * sd[l]) << l;
    EXPECT_NEAR(std::sqrt(r.gaussians[l].covariance(0, 0)), sd[l], 0.05 * sd[l]) << l;
  }
  EXPECT_NEAR(wsum, 1.0, 1e-12);

  // The same estimates from the k-means labels (what `paper` does) are far off:
  // the test would fail on them.
  std::vector<std::string> warnings;
  const Labelling km = kmeans(d.y, 3, KMeansOptions{100, 4}).labels;
  const auto hard = estimate_gaussians(d.y, km, 3, GaussianOptions{}, warnings);
  const auto counts = label_counts(km, 3);
  double worst = 0.0;
  for (int l = 0; l < 3; ++l)
    worst = std::max({worst, std::abs(hard[l].mean[0] - mean[l]) / (0.08 * sd[l]),
                      std::abs(static_cast<double>(counts[l]) / 40000.0 - w[l]) / 0.02});
  EXPECT_GT(worst, 1.0) << "k-means labels already give the mixture: the case does not test EM";

  // EM never lowers the log-likelihood: it ends above its k-means start, and
  // (a maximum) at least as high as the Gaussians of the true labels.
  MixtureOptions none = o;
  none.max_iterations = 0;
  EXPECT_GT(r.log_likelihood, fit_mixture(d.y, km, 3, none).log_likelihood);
  EXPECT_GT(r.log_likelihood, fit_mixture(d.y, d.truth, 3, none).log_likelihood);
  // Labels: the most probable component, which mostly matches the truth.
  EXPECT_EQ(r.labels.size(), d.truth.size());
  EXPECT_GT(test::agreement(r.labels, d.truth), 0.8);
}

TEST(Mixture, RecoversCorrelatedTwoDimensionalComponents) {
  const std::size_t n = 30000;
  Eigen::MatrixXd y(static_cast<Eigen::Index>(n), 2);
  Eigen::Matrix2d L0, L1;  // Cholesky factors of the true covariances
  L0 << 1.0, 0.0, 0.8, 0.6;   // Σ0 = [[1, 0.8], [0.8, 1]]
  L1 << 0.5, 0.0, -0.3, 0.9;  // Σ1 = [[0.25, -0.15], [-0.15, 0.9]]
  const Eigen::Vector2d m0(0.0, 0.0), m1(2.0, 1.0);
  SplitMix64 pick(3);
  test::Normal normal(8);
  for (std::size_t s = 0; s < n; ++s) {
    const Eigen::Vector2d z(normal(), normal());
    const bool second = pick.uniform() < 0.35;
    y.row(static_cast<Eigen::Index>(s)) = (second ? Eigen::Vector2d(m1 + L1 * z) : Eigen::Vector2d(m0 + L0 * z)).transpose();
  }
  const MixtureResult r = fit_mixture(y, 2, MixtureOptions{});
  ASSERT_EQ(r.gaussians.size(), 2u);
  // Label order: increasing mean of the first coordinate.
  EXPECT_NEAR(r.weights[0], 0.65, 0.015);
  EXPECT_NEAR(r.weights[1], 0.35, 0.015);
  EXPECT_NEAR((r.gaussians[0].mean - m0).norm(), 0.0, 0.05);
  EXPECT_NEAR((r.gaussians[1].mean - m1).norm(), 0.0, 0.05);
  EXPECT_NEAR((r.gaussians[0].covariance - L0 * L0.transpose()).cwiseAbs().maxCoeff(), 0.0, 0.06);
  EXPECT_NEAR((r.gaussians[1].covariance - L1 * L1.transpose()).cwiseAbs().maxCoeff(), 0.0, 0.06);
}

TEST(Mixture, DeterministicAndValidatesInput) {
  const Drawn d = draw_1d(2000, {0.6, 0.4}, {0.0, 2.0}, {1.0, 1.0}, 5);
  MixtureOptions o;
  o.seed = 9;
  const MixtureResult a = fit_mixture(d.y, 2, o), b = fit_mixture(d.y, 2, o);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.weights, b.weights);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_THROW(fit_mixture(d.y, Labelling(10, 0), 2, o), Error);
  EXPECT_THROW(fit_mixture(d.y, 0, o), Error);
}
