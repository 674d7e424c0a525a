// SPDX-License-Identifier: GPL-3.0-or-later
// Maximum pseudo-likelihood estimation of α, β (mrf::estimate_prior_mpl).

#include <mrf/estimate.hpp>

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include <mrf/anneal.hpp>
#include <mrf/energy.hpp>
#include <mrf/error.hpp>

#include "test_support.hpp"

using namespace mrf;

namespace {


SiteGraph periodic_four_neighbour_grid(int w) {
  std::vector<Pair> pairs;
  for (int j = 0; j < w; ++j)
    for (int i = 0; i < w; ++i) {
      const auto s = static_cast<SiteIndex>(j * w + i);
      pairs.push_back({s, static_cast<SiteIndex>(j * w + (i + 1) % w)});
      pairs.push_back({s, static_cast<SiteIndex>(((j + 1) % w) * w + i)});
    }
  return SiteGraph(static_cast<std::size_t>(w) * w, pairs, {});
}

}  // namespace

class PseudoLikelihoodRecovery : public ::testing::TestWithParam<std::tuple<double, double, int>> {};

TEST_P(PseudoLikelihoodRecovery, RecoversBetaAndAlphaOnAGibbsField) {
  const auto [beta, alpha2, C] = GetParam();
  const SiteGraph g = test::torus_grid(200, 200);
  std::vector<double> alpha = {1.0, alpha2};
  if (C == 3) alpha.push_back(1.2);
  const Labelling x = test::sample_prior(g, alpha, beta, 0.0, 23);
  const PriorEstimate est = estimate_prior_mpl(g, x, C);
  std::printf("MPL: beta %.3f -> %.4f, alpha2 %.3f -> %.4f (%d Newton iterations, %zu configurations)\n", beta,
              est.beta, alpha2, est.alpha[1], est.iterations, est.groups);
  EXPECT_EQ(est.method, PriorMethod::pseudo_likelihood);
  EXPECT_NEAR(est.beta, beta, 0.05 * beta);
  EXPECT_NEAR(est.alpha[1], alpha2, 0.05);
  if (C == 3) EXPECT_NEAR(est.alpha[2], 1.2, 0.05);
  EXPECT_DOUBLE_EQ(est.alpha[0], 1.0);
  EXPECT_DOUBLE_EQ(est.beta2, 0.0);
  EXPECT_GT(est.iterations, 0);
  EXPECT_TRUE(est.warnings.empty()) << est.warnings.front();
  // α held: β alone, as the em strategy uses it.
  PseudoLikelihoodOptions held;
  held.alpha = alpha;
  EXPECT_NEAR(estimate_prior_mpl(g, x, C, held).beta, beta, 0.05 * beta);
  // A wrong β is not a maximum: the field of a stronger prior gives a larger estimate.
  const Labelling stronger = test::sample_prior(g, alpha, 1.3 * beta, 0.0, 29);
  EXPECT_GT(estimate_prior_mpl(g, stronger, C).beta, est.beta * 1.15);
}

INSTANTIATE_TEST_SUITE_P(Fields, PseudoLikelihoodRecovery,
                         ::testing::Values(std::make_tuple(0.08, 1.3, 2), std::make_tuple(0.11, 0.8, 2),
                                           std::make_tuple(0.1, 1.1, 3)));

TEST(PseudoLikelihood, PairCliquesEstimateBeta2) {
  const SiteGraph g = periodic_four_neighbour_grid(150);
  const Labelling x = test::sample_prior(g, {1.0, 1.2}, 0.0, 0.3, 3);
  const PriorEstimate est = estimate_prior_mpl(g, x, 2);
  EXPECT_DOUBLE_EQ(est.beta, 0.0);
  EXPECT_NEAR(est.beta2, 0.3, 0.015);
  EXPECT_NEAR(est.alpha[1], 1.2, 0.05);
}

TEST(PseudoLikelihood, SmoothFieldGivesAFiniteBetaWithAWarning) {
  // Two half-planes: every site agrees with its neighbourhood majority, so
  // ln PL grows without bound in β; Derin–Elliott has no equation at all.
  const int w = 60;
  const SiteGraph g = test::torus_grid(w, w);
  Labelling x(g.size());
  for (std::size_t s = 0; s < x.size(); ++s) x[s] = static_cast<Label>((s % w) < static_cast<std::size_t>(w / 2));
  EXPECT_TRUE(estimate_prior(g, x, 2).fallback);
  const PriorEstimate est = estimate_prior_mpl(g, x, 2);
  EXPECT_TRUE(std::isfinite(est.beta));
  EXPECT_GT(est.beta, 0.3);  // strongly smoothing
  ASSERT_FALSE(est.warnings.empty());
  EXPECT_NE(est.warnings.front().find("ridge"), std::string::npos) << est.warnings.front();
}

TEST(PseudoLikelihood, RejectsBadInput) {
  const SiteGraph g = test::torus_grid(4, 4);
  EXPECT_THROW(estimate_prior_mpl(g, Labelling(15, 0), 2), Error);
  EXPECT_THROW(estimate_prior_mpl(g, Labelling(16, 2), 2), Error);
  PseudoLikelihoodOptions o;
  o.alpha = std::vector<double>{1.0};
  EXPECT_THROW(estimate_prior_mpl(g, Labelling(16, 0), 2, o), Error);
}
