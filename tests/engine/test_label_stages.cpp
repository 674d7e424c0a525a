// SPDX-License-Identifier: GPL-3.0-or-later
// The public stages of mrf::label, called alone, and the enum name tables.

#include <mrf/estimate_model.hpp>
#include <mrf/smooth_observations.hpp>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <mrf/error.hpp>
#include <mrf/label.hpp>
#include <mrf/mixture.hpp>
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

// spatial classifies the sites in chunks of rows: a row's log-densities do not
// depend on the rows given with it, for one and more dimensions.
TEST(GaussianLogDensities, ARowDoesNotDependOnTheRowsAroundIt) {
  for (const Eigen::Index d : {1, 2, 3}) {
    std::srand(static_cast<unsigned>(d));
    const Eigen::MatrixXd y = Eigen::MatrixXd::Random(40000, d) * 3.0;
    std::vector<Gaussian> g;
    for (int l = 0; l < 3; ++l) {
      const Eigen::MatrixXd a = Eigen::MatrixXd::Random(d, d);
      g.push_back({Eigen::VectorXd::Random(d), a * a.transpose() + 0.1 * Eigen::MatrixXd::Identity(d, d)});
    }
    const Eigen::MatrixXd whole = gaussian_log_densities(y, g);
    for (const Eigen::Index block : {1, 1000, 16384}) {
      for (Eigen::Index begin = 0; begin < y.rows(); begin += block) {
        const Eigen::Index rows = std::min(block, y.rows() - begin);
        const Eigen::MatrixXd part = gaussian_log_densities(y.middleRows(begin, rows), g);
        for (Eigen::Index r = 0; r < rows; ++r)
          for (int l = 0; l < 3; ++l)
            ASSERT_EQ(std::bit_cast<std::uint64_t>(part(r, l)), std::bit_cast<std::uint64_t>(whole(begin + r, l)))
                << "d " << d << " block " << block << " row " << begin + r;
      }
    }
  }
}

// spatial's model on a graph of several chunks of sites is the same on any
// number of threads.
TEST(EstimateModel, SpatialIsTheSameOnAnyThreadCount) {
  const SiteGraph g = test::torus_grid(300, 200);
  Labelling truth(g.size());
  for (std::size_t s = 0; s < g.size(); ++s) truth[s] = static_cast<Label>((s % 300) / 100);
  const Eigen::MatrixXd y1 = test::planted_observations(truth, {0.0, 1.0, 2.5}, 1.0, 4);
  Eigen::MatrixXd y2(y1.rows(), 2);
  y2 << y1, test::planted_observations(truth, {1.0, 0.0, -1.0}, 0.7, 5);
  for (const Eigen::MatrixXd* y : std::vector<const Eigen::MatrixXd*>{&y1, &y2}) {
    EstimationOptions o;
    o.strategy = Estimation::spatial;
    EstimationInputs one;
    one.threads = 1;
    const Labelling start = truth;
    const EstimatedModel expected = estimate_model(g, *y, start, 3, o, one);
    EXPECT_GT(expected.model.beta, 0.0);
    for (const int threads : {2, 3, 0}) {
      EstimationInputs in;
      in.threads = threads;
      const EstimatedModel m = estimate_model(g, *y, start, 3, o, in);
      EXPECT_EQ(m.model.beta, expected.model.beta) << threads;
      EXPECT_EQ(m.model.beta2, expected.model.beta2) << threads;
      EXPECT_EQ(m.model.alpha, expected.model.alpha) << threads;
      EXPECT_EQ(m.report.beta_scale, expected.report.beta_scale) << threads;
      EXPECT_EQ(m.report.prior.beta, expected.report.prior.beta) << threads;
    }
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
