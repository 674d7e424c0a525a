// SPDX-License-Identifier: GPL-3.0-or-later
// Conformance suite: every optimizer on tiny random models against the
// brute-force optimum, and the lower bounds of those that give one.

#include <mrf/icm.hpp>
#include <mrf/optimize.hpp>

#include <gtest/gtest.h>

#include <mrf/error.hpp>

#include "test_support.hpp"

using namespace mrf;

namespace {

using test::brute_force_minimum;
using test::random_model;
using test::RandomModel;

// E minus a constant, made non-negative: Σ (u_s − min u_s) + Σ w [x_s ≠ x_t].
double shifted(const Energy& e, double value) {
  double constant = 0.0;
  for (SiteIndex s = 0; s < e.graph().size(); ++s) {
    double m = INFINITY;
    for (int l = 0; l < e.labels(); ++l) m = std::min(m, e.unary(s, static_cast<Label>(l)));
    constant += m;
  }
  for (double w : e.graph().triple_weights()) constant -= 6.0 * e.beta() * w;
  for (double w : e.graph().pair_weights()) constant -= 2.0 * e.beta2() * w;
  return value - constant;
}

}  // namespace

class Conformance : public ::testing::TestWithParam<std::tuple<int, int, bool>> {};

TEST_P(Conformance, OptimizersAgainstBruteForce) {
  const auto [C, n, weighted] = GetParam();
  for (std::uint64_t seed = 1; seed <= 25; ++seed) {
    const RandomModel m = random_model(seed * 7919 + n, n, C, weighted);
    const Energy e(m.graph, m.model, m.y);
    const double optimum = brute_force_minimum(e);
    const Labelling start(static_cast<std::size_t>(n), 0);
    for (Optimizer method : {Optimizer::anneal, Optimizer::gibbs, Optimizer::icm, Optimizer::exact,
                             Optimizer::expansion, Optimizer::trws}) {
      if (method == Optimizer::exact && C > 2) {
        EXPECT_THROW(optimize(e, start, {method}), Error);
        continue;
      }
      for (bool polish : {false, true}) {
        if (polish && method == Optimizer::trws) continue;  // polish is of anneal and gibbs
        OptimizeOptions o;
        o.method = method;
        o.polish = polish;
        o.schedule.seed = seed;
        const OptimizeResult r = optimize(e, start, o);
        const std::string what = std::string(to_string(method)) + (polish ? "+polish" : "") + " seed " +
                                 std::to_string(seed);
        // Never an energy other than the recomputed one, never below the optimum.
        ASSERT_DOUBLE_EQ(r.energy, e.total(r.labels)) << what;
        ASSERT_GE(r.energy, optimum - 1e-9) << what;
        if (method == Optimizer::exact) ASSERT_NEAR(r.energy, optimum, 1e-9) << what;
        if (method == Optimizer::expansion)  // Boykov et al. 2001: within 2x for Potts
          ASSERT_LE(shifted(e, r.energy), 2.0 * shifted(e, optimum) + 1e-9) << what;
        // A lower bound exactly where the method gives one, and never above the optimum.
        ASSERT_EQ(r.lower_bound.has_value(), method == Optimizer::exact || method == Optimizer::trws) << what;
        if (r.lower_bound) ASSERT_LE(*r.lower_bound, optimum + 1e-9 * std::max(1.0, std::abs(optimum))) << what;
        if (method == Optimizer::exact) ASSERT_NEAR(*r.lower_bound, optimum, 1e-9) << what;
        if (method == Optimizer::icm || polish) {
          // A local minimum: no single-site change lowers U.
          for (SiteIndex s = 0; s < static_cast<SiteIndex>(n); ++s)
            for (int l = 0; l < C; ++l) ASSERT_GE(e.delta(r.labels, s, static_cast<Label>(l)), -1e-9) << what;
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(TinyModels, Conformance,
                         ::testing::Values(std::make_tuple(2, 6, false), std::make_tuple(2, 10, false),
                                           std::make_tuple(3, 6, false), std::make_tuple(3, 8, false)));
INSTANTIATE_TEST_SUITE_P(TinyWeightedModels, Conformance,
                         ::testing::Values(std::make_tuple(2, 6, true), std::make_tuple(2, 10, true),
                                           std::make_tuple(3, 6, true), std::make_tuple(3, 8, true)));

TEST(GraphCut, ModelsTheCutsCannotRepresentAreRefused) {
  RandomModel m = random_model(3, 6, 2);
  m.model.beta = -0.5;
  const Energy e(m.graph, m.model, m.y);
  EXPECT_THROW(minimize_exact(e), Error);
  EXPECT_THROW(alpha_expansion(e, Labelling(6, 0)), Error);
  EXPECT_THROW(parse_optimizer("simplex"), Error);
  EXPECT_EQ(parse_optimizer("expansion"), Optimizer::expansion);
}

TEST(GraphCut, ExactBeatsAnnealingOnAPlantedGrid) {
  const SiteGraph g = test::torus_grid(60, 60);
  Labelling truth(g.size());
  for (std::size_t s = 0; s < g.size(); ++s) truth[s] = static_cast<Label>((s % 60) < 30);
  const Eigen::MatrixXd y = test::planted_observations(truth, {0.0, 1.0}, 1.0, 6);
  Model m;
  m.alpha = {1.0, 1.0};
  m.beta = 0.3;
  m.gaussians = {{Eigen::VectorXd::Constant(1, 0.0), Eigen::MatrixXd::Ones(1, 1)},
                 {Eigen::VectorXd::Constant(1, 1.0), Eigen::MatrixXd::Ones(1, 1)}};
  const Energy e(g, m, y);
  const OptimizeResult exact = minimize_exact(e);
  const OptimizeResult annealed = anneal(e, Labelling(g.size(), 0), {});
  EXPECT_LE(exact.energy, annealed.energy);
  const OptimizeResult expanded = alpha_expansion(e, Labelling(g.size(), 0));
  EXPECT_LE(exact.energy, expanded.energy + 1e-9);
  EXPECT_GT(test::agreement(exact.labels, truth), 0.97);
}

// Cuts on a graph whose flow network spans megabytes: with two labels expansion reaches the
// exact minimum, and with three its result admits no improving single-site
// change, since every such change is an expansion move.
TEST(GraphCut, LargeNetworksKeepTheirGuarantees) {
  const SiteGraph g = test::torus_grid(220, 220);
  for (const int C : {2, 3}) {
    Labelling truth(g.size());
    for (std::size_t s = 0; s < g.size(); ++s) truth[s] = static_cast<Label>((s % 220) * C / 220);
    std::vector<double> means;
    for (int l = 0; l < C; ++l) means.push_back(l);
    const Eigen::MatrixXd y = test::planted_observations(truth, means, 1.0, 8 + C);
    Model m;
    m.alpha.assign(C, 1.0);
    m.beta = 0.3;
    for (int l = 0; l < C; ++l)
      m.gaussians.push_back({Eigen::VectorXd::Constant(1, l), Eigen::MatrixXd::Ones(1, 1)});
    const Energy e(g, m, y);
    const OptimizeResult expanded = alpha_expansion(e, Labelling(g.size(), 0));
    EXPECT_NEAR(expanded.energy, e.total(expanded.labels), 1e-9 * std::abs(expanded.energy));
    if (C == 2) {
      const OptimizeResult exact = minimize_exact(e);
      EXPECT_NEAR(exact.energy, expanded.energy, 1e-9 * std::abs(exact.energy));
    }
    const OptimizeResult polished = icm(e, expanded.labels);
    EXPECT_EQ(polished.labels, expanded.labels) << "C " << C;
    EXPECT_GT(test::agreement(expanded.labels, truth), 0.9) << "C " << C;
  }
}
