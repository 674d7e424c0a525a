// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/energy.hpp>

#include <cmath>
#include <numbers>

#include <Eigen/LU>

#include <gtest/gtest.h>

#include <mrf/error.hpp>

#include "test_support.hpp"

using namespace mrf;

namespace {

// The energy written straight from the formula, independently of Energy:
// γ summed over ordered pairs of every clique, times its weight (w3, w2: empty
// for weights 1), Gaussian NLL written out.
double reference_energy(const SiteGraph& g, const Model& m, const Eigen::MatrixXd& y, const Labelling& x,
                        const std::vector<double>& w3 = {}, const std::vector<double>& w2 = {}) {
  double u = 0.0;
  for (std::size_t s = 0; s < x.size(); ++s) {
    u += m.alpha[x[s]];
    if (m.gaussians.empty()) continue;
    const double mu = m.gaussians[x[s]].mean[0], var = m.gaussians[x[s]].covariance(0, 0);
    const double r = y(static_cast<Eigen::Index>(s), 0) - mu;
    u += m.observation == ObservationEnergy::nll ? 0.5 * r * r / var + 0.5 * std::log(2 * std::numbers::pi * var)
                                                 : r * r / var;
  }
  for (std::size_t i = 0; i < g.triples().size(); ++i) {
    const Triple& t = g.triples()[i];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (a != b) u -= m.beta * (w3.empty() ? 1.0 : w3[i]) * (x[t[a]] == x[t[b]]);
  }
  for (std::size_t i = 0; i < g.pairs().size(); ++i) {
    const Pair& p = g.pairs()[i];
    u -= m.beta2 * (w2.empty() ? 1.0 : w2[i]) * 2.0 * (x[p[0]] == x[p[1]]);
  }
  return u;
}

Model scalar_model(int C, double beta, double beta2, ObservationEnergy conv) {
  Model m;
  m.observation = conv;
  m.beta = beta;
  m.beta2 = beta2;
  for (int l = 0; l < C; ++l) {
    m.alpha.push_back(0.3 * l - 0.1);
    m.gaussians.push_back({Eigen::VectorXd::Constant(1, 1.5 * l), Eigen::MatrixXd::Constant(1, 1, 0.5 + 0.25 * l)});
  }
  return m;
}

// Tiny graph: 7 sites, triangles and pairs overlapping, one isolated site.
SiteGraph tiny_graph() { return SiteGraph(7, {{0, 1}, {4, 5}, {1, 5}}, {{0, 1, 2}, {1, 2, 3}, {2, 3, 4}, {0, 2, 4}}); }

}  // namespace

class EnergyBruteForce : public ::testing::TestWithParam<std::tuple<int, ObservationEnergy, bool>> {};

TEST_P(EnergyBruteForce, AllLabellingsMatchReferenceAndDelta) {
  const auto [C, conv, weighted] = GetParam();
  // Weighted: one clique of each kind of weight 0, the others not 1.
  const std::vector<double> w3 = weighted ? std::vector<double>{1.5, 0.0, 3.0, 0.25} : std::vector<double>{};
  const std::vector<double> w2 = weighted ? std::vector<double>{0.5, 0.0, 2.25} : std::vector<double>{};
  const SiteGraph g = tiny_graph().with_weights(w2, w3);
  ASSERT_EQ(g.weighted(), weighted);
  const Model m = scalar_model(C, 0.7, 0.4, conv);
  Eigen::MatrixXd y(7, 1);
  y << -0.3, 0.2, 1.9, 2.5, 0.9, 3.1, -1.0;
  const Energy energy(g, m, y);
  Labelling x(7, 0);
  std::size_t total = 1;
  for (int i = 0; i < 7; ++i) total *= static_cast<std::size_t>(C);
  double best = INFINITY;
  for (std::size_t code = 0; code < total; ++code) {
    std::size_t c = code;
    for (int i = 0; i < 7; ++i) x[i] = static_cast<Label>(c % C), c /= C;
    const double u = energy.total(x);
    ASSERT_NEAR(u, reference_energy(g, m, y, x, w3, w2), 1e-9);
    best = std::min(best, u);
    for (SiteIndex s = 0; s < 7; ++s)
      for (int l = 0; l < C; ++l) {
        Labelling x2 = x;
        x2[s] = static_cast<Label>(l);
        ASSERT_NEAR(energy.delta(x, s, static_cast<Label>(l)), energy.total(x2) - u, 1e-9);
      }
  }
  EXPECT_TRUE(std::isfinite(best));
}

INSTANTIATE_TEST_SUITE_P(Conventions, EnergyBruteForce,
                         ::testing::Combine(::testing::Values(2, 3),
                                            ::testing::Values(ObservationEnergy::nll, ObservationEnergy::paper),
                                            ::testing::Bool()));

TEST(Energy, ThreeEqualLabelsOnATriangleGiveMinusSix) {
  const SiteGraph g(3, {}, {{0, 1, 2}});
  Model m;
  m.alpha = {0.0, 0.0};
  m.beta = 1.0;
  const Energy e(g, m, Eigen::MatrixXd());
  EXPECT_DOUBLE_EQ(e.total({1, 1, 1}), -6.0);
  EXPECT_DOUBLE_EQ(e.total({1, 1, 0}), -2.0);
  EXPECT_DOUBLE_EQ(e.total({0, 1, 0}), -2.0);
}

TEST(Energy, DeltaMatchesFullEnergyOnRandomLabellings) {
  const SiteGraph g = test::torus_grid(12, 9);
  const Model m = scalar_model(4, 1.3, 0.0, ObservationEnergy::nll);
  Eigen::MatrixXd y(static_cast<Eigen::Index>(g.size()), 1);
  test::Normal normal(5);
  for (Eigen::Index i = 0; i < y.rows(); ++i) y(i, 0) = 2.0 * normal();
  const Energy energy(g, m, y);
  SplitMix64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    Labelling x(g.size());
    for (auto& l : x) l = static_cast<Label>(rng.next() % 4);
    const auto s = static_cast<SiteIndex>(rng.next() % g.size());
    const auto l = static_cast<Label>(rng.next() % 4);
    Labelling x2 = x;
    x2[s] = l;
    ASSERT_NEAR(energy.delta(x, s, l), energy.total(x2) - energy.total(x), 1e-8);
  }
}

TEST(Energy, MultivariateObservationEnergies) {
  Gaussian g{Eigen::Vector2d(1.0, -2.0), Eigen::Matrix2d{{2.0, 0.5}, {0.5, 1.0}}};
  const Eigen::Vector2d y(0.5, 0.0);
  const Eigen::Vector2d r = y - g.mean;
  const double maha = r.dot(g.covariance.inverse() * r);
  const double logdet = std::log((2 * std::numbers::pi * g.covariance).determinant());
  EXPECT_NEAR(observation_energy(y, g, ObservationEnergy::paper), maha, 1e-12);
  EXPECT_NEAR(observation_energy(y, g, ObservationEnergy::nll), 0.5 * maha + 0.5 * logdet, 1e-12);
}

TEST(Energy, RejectsSingularCovarianceAndBadLabels) {
  const SiteGraph g(2, {{0, 1}}, {});
  Model m;
  m.alpha = {0.0, 0.0};
  m.gaussians = {{Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Zero(1, 1)},
                 {Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Ones(1, 1)}};
  EXPECT_THROW(Energy(g, m, Eigen::MatrixXd::Zero(2, 1)), Error);
  m.gaussians[0].covariance(0, 0) = 1.0;
  const Energy e(g, m, Eigen::MatrixXd::Zero(2, 1));
  EXPECT_THROW(e.total({0, 2}), Error);
  EXPECT_THROW(e.total({0}), Error);
  EXPECT_THROW(Energy(g, m, Eigen::MatrixXd::Zero(3, 1)), Error);
}

TEST(Energy, SameTableAndTotalsOnAnyNumberOfThreads) {
  // More than one chunk of sites (32,768) and of triangles (65,536).
  const SiteGraph g = test::torus_grid(300, 200);
  Labelling x(g.size());
  for (std::size_t s = 0; s < g.size(); ++s) x[s] = static_cast<Label>((s * 7 / 1000) % 3);
  const Eigen::MatrixXd y = test::planted_observations(x, {0.0, 1.0, 2.5}, 1.0, 5);
  Model m;
  m.alpha = {0.2, 0.0, 0.4};
  m.beta = 0.35;
  for (int l = 0; l < 3; ++l)
    m.gaussians.push_back({Eigen::VectorXd::Constant(1, 1.1 * l), Eigen::MatrixXd::Constant(1, 1, 0.5 + l)});
  const Energy one(g, m, y, 1);
  for (int threads : {2, 3, 0}) {
    const Energy many(g, m, y, threads);
    std::size_t differ = 0;
    for (SiteIndex s = 0; s < g.size(); ++s)
      for (Label l = 0; l < 3; ++l) differ += many.unary(s, l) != one.unary(s, l);
    EXPECT_EQ(differ, 0u) << threads;
    EXPECT_EQ(one.total(x, threads), one.total(x, 1)) << threads;
  }
  // The chunked clique sum against a naive count of equal pairs per triangle.
  long long equal = 0;
  for (const Triple& t : g.triples())
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b) equal += x[t[a]] == x[t[b]];
  EXPECT_NEAR(one.total(x, 2), one.unary_total(x) - 2.0 * m.beta * static_cast<double>(equal), 1e-6);
  EXPECT_THROW(Energy(g, m, y, -1), Error);
  EXPECT_THROW(one.total(x, -1), Error);
}
