// SPDX-License-Identifier: GPL-3.0-or-later
// The public stages of mrf::label, called alone, and the enum name tables.

#include <mrf/estimate_model.hpp>
#include <mrf/smooth_observations.hpp>

#include <string>

#include <gtest/gtest.h>

#include <mrf/error.hpp>
#include <mrf/label.hpp>
#include <mrf/select_labels.hpp>

#include "test_support.hpp"

using namespace mrf;

TEST(SmoothObservations, AveragesEachSiteWithItsNeighbours) {
  const SiteGraph path(3, {{0, 1}, {1, 2}}, {});
  Eigen::MatrixXd y(3, 2);
  y << 0.0, 6.0, 3.0, 3.0, 6.0, 0.0;
  const Eigen::MatrixXd once = smooth_observations(path, y, 1);
  EXPECT_DOUBLE_EQ(once(0, 0), 1.5);
  EXPECT_DOUBLE_EQ(once(1, 0), 3.0);
  EXPECT_DOUBLE_EQ(once(2, 0), 4.5);
  EXPECT_DOUBLE_EQ(once(0, 1), 4.5);
  const Eigen::MatrixXd twice = smooth_observations(path, y, 2);
  EXPECT_DOUBLE_EQ(twice(0, 0), (1.5 + 3.0) / 2.0);  // synchronous: both read the first pass
  EXPECT_EQ(smooth_observations(path, y, 0), y);
  EXPECT_THROW(smooth_observations(path, y, -1), Error);
  EXPECT_THROW(smooth_observations(path, Eigen::MatrixXd::Zero(2, 1), 1), Error);
}

// The model label() reports is the one estimate_model gives on its start labels.
TEST(EstimateModel, IsTheModelOfLabel) {
  const SiteGraph g = test::torus_grid(30, 30);
  Labelling truth(g.size());
  for (std::size_t s = 0; s < g.size(); ++s) truth[s] = static_cast<Label>((s % 30) < 15);
  const Eigen::MatrixXd y = test::planted_observations(truth, {0.0, 2.0}, 1.0, 4);
  for (const Estimation e : {Estimation::paper, Estimation::spatial}) {
    LabelOptions o = test::paper_nll_options();
    o.estimation.strategy = e;
    const LabelResult r = label(g, y, o);
    const EstimatedModel m = estimate_model(g, y, r.filtered_labels, 2, o.estimation);
    EXPECT_EQ(m.model.beta, r.model.beta) << to_string(e);
    EXPECT_EQ(m.model.alpha, r.model.alpha) << to_string(e);
    EXPECT_EQ(m.model.gaussians[1].mean, r.model.gaussians[1].mean) << to_string(e);
    EXPECT_EQ(m.report.beta_scale, r.beta_scale) << to_string(e);
  }
}

TEST(EstimateModel, RejectsWhatItCannotEstimate) {
  const SiteGraph g = test::torus_grid(8, 8);
  const Labelling labels(g.size(), 0);
  const Eigen::MatrixXd y = Eigen::MatrixXd::Random(64, 1);
  EstimationOptions em;
  em.strategy = Estimation::em;  // μ, Σ and α come from the mixture, which is missing
  EXPECT_THROW(estimate_model(g, y, labels, 2, em), Error);
  EstimationOptions alpha;
  alpha.alpha = std::vector<double>{0.0, 1.0, 2.0};
  EXPECT_THROW(estimate_model(g, y, labels, 2, alpha), Error);
}

TEST(EnumNames, EveryNameParsesBackAndOthersAreRefused) {
  for (const auto& e : optimizer_names) EXPECT_EQ(parse_optimizer(e.name), e.value) << e.name;
  for (const auto& e : estimation_names) EXPECT_EQ(parse_estimation(e.name), e.value) << e.name;
  for (const auto& e : observation_energy_names) EXPECT_EQ(parse_observation_energy(e.name), e.value) << e.name;
  for (const auto& e : label_criterion_names) EXPECT_EQ(parse_label_criterion(e.name), e.value) << e.name;
  for (const auto& e : label_preset_names) EXPECT_EQ(parse_label_preset(e.name), e.value) << e.name;
  EXPECT_EQ(to_string(Optimizer::automatic), "auto");
  EXPECT_EQ(to_string(Estimation::automatic), "auto");
  // The report's estimation.method and estimation.grouping (docs/cli.md).
  EXPECT_EQ(to_string(PriorMethod::derin_elliott), "derin-elliott");
  EXPECT_EQ(to_string(PriorMethod::pseudo_likelihood), "pseudo-likelihood");
  EXPECT_EQ(to_string(DerinElliottGrouping::configuration), "configuration");
  EXPECT_EQ(to_string(DerinElliottGrouping::difference), "difference");
  try {
    parse_optimizer("annealing");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown optimizer 'annealing' (expected auto, anneal, gibbs, icm, exact, expansion or trws)");
  }
  EXPECT_THROW(parse_label_preset("Paper"), Error);
  EXPECT_EQ(enum_help(observation_energy_names),
            "nll (Gaussian negative log-likelihood), paper (eq. 12 as printed)");
}

TEST(LabelPresets, PaperIsThePapersPipeline) {
  const LabelOptions p = preset_options(LabelPreset::paper);
  EXPECT_EQ(p.estimation.strategy, Estimation::paper);
  EXPECT_EQ(p.observation, ObservationEnergy::paper);
  EXPECT_EQ(p.optimizer.method, Optimizer::anneal);
  EXPECT_FALSE(p.optimizer.polish);
  EXPECT_EQ(p.optimizer.schedule.iterations, 50);
  EXPECT_EQ(p.optimizer.schedule.t1, 4.0);
  EXPECT_EQ(p.optimizer.schedule.cooling, 0.97);
}
