// SPDX-License-Identifier: GPL-3.0-or-later
// Robust starts: k-means restarts, no empty label unsaid, no optimizer result
// above its start, impossible C skipped by the automatic choice of C.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <mrf/energy.hpp>
#include <mrf/error.hpp>
#include <mrf/grid_graph.hpp>
#include <mrf/kmeans.hpp>
#include <mrf/label.hpp>
#include <mrf/optimize.hpp>
#include <mrf/select_labels.hpp>

#include "test_support.hpp"

using namespace mrf;

namespace {

// A 64 x 48 grey image of four quadrants of grey 20, 50, 80, 230 (row-major,
// top left, top right, bottom left, bottom right) plus N(0, 15²) noise,
// rounded and clamped to [0, 255] as a PGM holds it. Three close values and
// one far: a single k-means++ run often spends two centres on the far
// quadrant's noise and merges two of the close ones.
struct Quadrants {
  static constexpr int width = 64, height = 48;
  SiteGraph graph = grid_site_graph(width, height);
  Labelling truth = Labelling(width * height);
  Eigen::MatrixXd y = Eigen::MatrixXd(width * height, 1);

  Quadrants() {
    const double means[4] = {20, 50, 80, 230};
    test::Normal normal(1);
    for (int r = 0; r < height; ++r)
      for (int c = 0; c < width; ++c) {
        const int q = (r < height / 2 ? 0 : 2) + (c < width / 2 ? 0 : 1), s = r * width + c;
        truth[s] = static_cast<Label>(q);
        y(s, 0) = std::clamp(std::round(means[q] + 15.0 * normal()), 0.0, 255.0);
      }
  }
};

bool contains(const std::vector<std::string>& warnings, const std::string& needle) {
  return std::any_of(warnings.begin(), warnings.end(),
                     [&](const std::string& w) { return w.find(needle) != std::string::npos; });
}

}  // namespace

// The image command's defaults (automatic estimation and optimizer) find the
// four quadrants for every seed tried; one k-means++ run merged two of them
// for seeds 0, 1 and 2.
TEST(RobustStarts, FourQuadrantImageFindsAllFourForEverySeed) {
  const Quadrants q;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    LabelOptions o = test::paper_nll_options();
    o.labels = 4;
    o.seed = seed;
    o.estimation.strategy = Estimation::automatic;
    o.optimizer.method = Optimizer::automatic;
    const LabelResult r = label(q.graph, q.y, o);
    EXPECT_GT(test::best_match_accuracy(r.labels, q.truth, 4), 0.95) << "seed " << seed;
    EXPECT_GT(test::best_match_accuracy(r.kmeans_labels, q.truth, 4), 0.9) << "seed " << seed;
    for (std::size_t count : label_counts(r.kmeans_labels, 4)) EXPECT_GT(count, 100u) << "seed " << seed;
    EXPECT_EQ(r.kmeans_restarts, 8);
  }
}

// The kept run is the one of lowest within-cluster sum of squares: never
// above the single run of the same seed, and its reported sum is that of
// its labels.
TEST(RobustStarts, KMeansKeepsTheRestartOfLowestSumOfSquares) {
  const Quadrants q;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    KMeansOptions one;
    one.seed = seed;
    one.restarts = 1;
    KMeansOptions eight = one;
    eight.restarts = 8;
    const KMeansResult a = kmeans(q.y, 4, one), b = kmeans(q.y, 4, eight);
    EXPECT_EQ(a.restarts, 1);
    EXPECT_EQ(b.restarts, 8);
    EXPECT_LE(b.sum_of_squares, a.sum_of_squares);
    double sum[4] = {}, count[4] = {}, wss = 0.0;
    for (Eigen::Index i = 0; i < q.y.rows(); ++i) sum[b.labels[i]] += q.y(i, 0), ++count[b.labels[i]];
    for (Eigen::Index i = 0; i < q.y.rows(); ++i) {
      const double r = q.y(i, 0) - sum[b.labels[i]] / count[b.labels[i]];
      wss += r * r;
    }
    EXPECT_NEAR(b.sum_of_squares, wss, 1e-9 * wss);
    EXPECT_GE(b.restart, 0);
    EXPECT_LT(b.restart, 8);
    // Same seed, same result, on any number of threads.
    eight.threads = 2;
    EXPECT_EQ(kmeans(q.y, 4, eight).labels, b.labels);
  }
  KMeansOptions none;
  none.restarts = 0;
  EXPECT_THROW(kmeans(q.y, 4, none), Error);
}

// C far above what a small graph supports: the labels the result leaves
// empty are named in the warnings.
TEST(RobustStarts, EmptyLabelsOfTheResultAreNamedInWarnings) {
  const SiteGraph g = test::torus_grid(16, 16);
  Labelling truth(g.size());
  for (std::size_t s = 0; s < g.size(); ++s) truth[s] = static_cast<Label>((s % 16) / 8);
  const Eigen::MatrixXd y = test::planted_observations(truth, {0.0, 4.0}, 1.0, 5);
  LabelOptions o = test::paper_nll_options();
  o.labels = 40;
  o.estimation.strategy = Estimation::automatic;
  o.optimizer.method = Optimizer::automatic;
  const LabelResult r = label(g, y, o);
  const std::size_t empty = static_cast<std::size_t>(std::count(r.label_counts.begin(), r.label_counts.end(), 0));
  ASSERT_GT(empty, 0u);
  EXPECT_TRUE(contains(r.warnings, std::to_string(empty) + " of 40 labels are empty")) << ::testing::PrintToString(r.warnings);
  // Every label used: no such warning.
  o.labels = 2;
  const LabelResult two = label(g, y, o);
  EXPECT_FALSE(contains(two.warnings, "empty")) << ::testing::PrintToString(two.warnings);
  EXPECT_EQ(empty_labels({3, 0, 0, 0, 2, 0}), "4 of 6 labels are empty (1-3, 5)");
  EXPECT_EQ(empty_labels({0, 1}), "1 of 2 labels is empty (0)");
  EXPECT_EQ(empty_labels({1, 1}), "");
}

namespace {

// Three bands on a 30 x 30 torus, Δμ/σ = 2, the true Gaussians and β = 0.5:
// the true labels are a deep minimum that sweeps at high temperature leave.
struct Bands {
  SiteGraph graph = test::torus_grid(30, 30);
  Labelling truth = Labelling(900);
  Model model;
  Eigen::MatrixXd y;

  Bands() {
    for (std::size_t s = 0; s < 900; ++s) truth[s] = static_cast<Label>((s % 30) / 10);
    y = test::planted_observations(truth, {0.0, 2.0, 4.0}, 1.0, 9);
    for (int l = 0; l < 3; ++l)
      model.gaussians.push_back(Gaussian{Eigen::VectorXd::Constant(1, 2.0 * l), Eigen::MatrixXd::Identity(1, 1)});
    model.alpha = {0.0, 0.0, 0.0};
    model.beta = 0.5;
  }
};

}  // namespace

// From the truth, every optimizer returns a labelling of energy at most the
// start's; annealing hot and short (3 sweeps at T = 50) only moves away, so
// it keeps its start and says so.
TEST(RobustStarts, NoOptimizerEndsAboveItsStart) {
  const Bands b;
  const Energy e(b.graph, b.model, b.y);
  const double start = e.total(b.truth);
  for (Optimizer method : {Optimizer::anneal, Optimizer::gibbs, Optimizer::icm, Optimizer::expansion}) {
    for (bool polish : {false, true}) {
      OptimizeOptions o;
      o.method = method;
      o.polish = polish;
      o.schedule.t1 = 50.0;
      o.schedule.cooling = 1.0;
      o.schedule.iterations = 3;
      const OptimizeResult r = optimize(e, b.truth, o);
      const std::string what = std::string(to_string(method)) + (polish ? "+polish" : "");
      EXPECT_LE(r.energy, start) << what;
      EXPECT_DOUBLE_EQ(r.energy, e.total(r.labels)) << what;
      EXPECT_DOUBLE_EQ(r.start_energy, start) << what;
      if ((method == Optimizer::anneal || method == Optimizer::gibbs) && !polish) {
        EXPECT_TRUE(r.start_kept) << what;
        EXPECT_EQ(r.labels, b.truth) << what;
        EXPECT_GT(*std::min_element(r.trace.begin(), r.trace.end()), start) << what;  // the run did end above
      }
    }
  }
}

// Cold first sweeps then heating (K = 4): the energy falls, then rises; the
// lowest labelling seen after a sweep is returned, not the last.
TEST(RobustStarts, AnnealingReturnsTheLowestLabellingSeen) {
  const Bands b;
  const Energy e(b.graph, b.model, b.y);
  Labelling start(900);
  for (std::size_t s = 0; s < 900; ++s) start[s] = static_cast<Label>(s % 3);
  OptimizeOptions o;
  o.schedule.t1 = 0.05;
  o.schedule.cooling = 4.0;
  o.schedule.iterations = 8;
  const OptimizeResult r = optimize(e, start, o);
  ASSERT_EQ(r.trace.size(), 8u);
  const double lowest = *std::min_element(r.trace.begin(), r.trace.end());
  ASSERT_GT(r.trace.back(), lowest + 1.0);  // the schedule did end above its best
  EXPECT_NEAR(r.energy, lowest, 1e-6 * std::abs(lowest));
  EXPECT_DOUBLE_EQ(r.energy, e.total(r.labels));
  EXPECT_FALSE(r.start_kept);
}

// Through label(): the result is never above the filtered k-means labels the
// paper's annealing starts from, nor above the k-means labels, and a start
// that wins is reported.
TEST(RobustStarts, LabelKeepsAStartThatHotAnnealingCannotBeat) {
  const Quadrants q;
  LabelOptions o = test::paper_nll_options();
  o.labels = 4;
  o.optimizer.schedule.t1 = 1000.0;
  o.optimizer.schedule.cooling = 1.0;
  o.optimizer.schedule.iterations = 2;
  const LabelResult r = label(q.graph, q.y, o);
  const Energy e(q.graph, r.model, q.y);
  const double start = e.total(r.filtered_labels), kmeans = e.total(r.kmeans_labels);
  EXPECT_LE(r.final_energy, start);
  EXPECT_LE(r.final_energy, kmeans);
  EXPECT_DOUBLE_EQ(r.start_energy, start);
  ASSERT_FALSE(r.kept_start.empty());
  EXPECT_EQ(r.labels, r.kept_start == "kmeans" ? r.kmeans_labels : r.filtered_labels) << r.kept_start;
  EXPECT_TRUE(contains(r.warnings, "; they are the result"));
}

// A C whose labelling fails is skipped with a warning naming it, and the
// others are still tried (here the exact optimizer, which takes C ≤ 2 only).
TEST(RobustStarts, SelectLabelsSkipsACThatCannotBeLabelled) {
  const Bands b;
  LabelOptions o = test::paper_nll_options();
  o.optimizer.method = Optimizer::exact;
  SelectLabelsOptions sel;
  sel.min_labels = 1;
  sel.max_labels = 4;
  const SelectLabelsResult r = select_labels(b.graph, b.y, o, sel);
  ASSERT_EQ(r.scores.size(), 2u);
  EXPECT_EQ(r.scores[0].labels, 1);
  EXPECT_EQ(r.scores[1].labels, 2);
  EXPECT_TRUE(contains(r.warnings, "labels 3 skipped: ")) << ::testing::PrintToString(r.warnings);
  EXPECT_TRUE(contains(r.warnings, "labels 4 skipped: "));
  sel.min_labels = 3;  // nothing left: the first C's error
  EXPECT_THROW(select_labels(b.graph, b.y, o, sel), Error);
}

// A C whose labelling leaves labels empty is marked excluded with the labels
// it left empty; the others are not.
TEST(RobustStarts, SelectLabelsMarksExcludedC) {
  const SiteGraph g = test::torus_grid(16, 16);
  Labelling truth(g.size());
  for (std::size_t s = 0; s < g.size(); ++s) truth[s] = static_cast<Label>((s % 16) / 8);
  const Eigen::MatrixXd y = test::planted_observations(truth, {0.0, 4.0}, 1.0, 5);
  LabelOptions o = test::paper_nll_options();
  o.estimation.strategy = Estimation::automatic;
  o.optimizer.method = Optimizer::automatic;
  SelectLabelsOptions sel;
  sel.min_labels = 2;
  sel.max_labels = 12;
  const SelectLabelsResult r = select_labels(g, y, o, sel);
  int excluded = 0;
  for (const LabelScore& sc : r.scores) {
    if (sc.labels_used < sc.labels) {
      ++excluded;
      EXPECT_NE(sc.excluded.find(std::to_string(sc.labels - sc.labels_used) + " of " + std::to_string(sc.labels)),
                std::string::npos)
          << sc.labels << ": " << sc.excluded;
    } else {
      EXPECT_EQ(sc.excluded, "") << sc.labels;
    }
  }
  EXPECT_GT(excluded, 0);
  EXPECT_FALSE(contains(r.warnings, "no C of the range used all its labels"));
  EXPECT_EQ(r.scores[static_cast<std::size_t>(r.chosen - sel.min_labels)].excluded, "");
}
