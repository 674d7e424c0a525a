// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/clique_weights.hpp>
#include <mrf/contrast_weights.hpp>

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include <mrf/error.hpp>
#include <mrf/grid_graph.hpp>
#include <mrf/label.hpp>

#include "temp_dir.hpp"

using namespace mrf;

namespace {

// 4 sites: pairs {0, 1} and {1, 2}, the triple {1, 2, 3}.
SiteGraph small_graph() { return SiteGraph(4, {{0, 1}, {1, 2}}, {{1, 2, 3}}); }

}  // namespace

TEST(ContrastWeights, HandWorkedValuesWithEstimatedSigma) {
  Eigen::MatrixXd y(4, 1);
  y << 0, 0, 2, 2;
  // Squared differences: pairs 0 and 4; the triple's pairs 4, 0, 4.
  // σ² = (0 + 4 + 4 + 0 + 4) / 5 = 2.4; the triple takes its largest, 4.
  const ContrastWeightResult r = contrast_weights(small_graph(), y);
  EXPECT_NEAR(r.sigma, std::sqrt(2.4), 1e-12);
  ASSERT_EQ(r.weights.pairs.size(), 2u);
  ASSERT_EQ(r.weights.triples.size(), 1u);
  EXPECT_DOUBLE_EQ(r.weights.pairs[0], 1.0);
  EXPECT_NEAR(r.weights.pairs[1], std::exp(-4.0 / 4.8), 1e-12);
  EXPECT_NEAR(r.weights.triples[0], std::exp(-4.0 / 4.8), 1e-12);
}

TEST(ContrastWeights, EuclideanOverColumnsWithAGivenSigma) {
  const SiteGraph g(2, {{0, 1}}, {});
  Eigen::MatrixXd y(2, 2);
  y << 0, 0, 3, 4;
  const ContrastWeightResult r = contrast_weights(g, y, {.sigma = 5.0});
  EXPECT_DOUBLE_EQ(r.sigma, 5.0);
  EXPECT_NEAR(r.weights.pairs[0], std::exp(-0.5), 1e-12);
}

TEST(ContrastWeights, ConstantObservationsGiveWeightOne) {
  const Eigen::MatrixXd y = Eigen::MatrixXd::Constant(4, 1, 7.0);
  const ContrastWeightResult r = contrast_weights(small_graph(), y);
  EXPECT_EQ(r.sigma, 0.0);
  EXPECT_EQ(r.weights.pairs, (std::vector<double>{1.0, 1.0}));
  EXPECT_EQ(r.weights.triples, (std::vector<double>{1.0}));
}

TEST(ContrastWeights, AStepImageIsCheapToCutAtTheStepOnly) {
  // 6 x 4 image, 0 left of column 3 and 10 from it: only the pairs across the
  // step are cheap.
  const SiteGraph g = grid_site_graph(6, 4);
  Eigen::MatrixXd y(24, 1);
  for (int i = 0; i < 24; ++i) y(i, 0) = i % 6 >= 3 ? 10.0 : 0.0;
  const ContrastWeightResult r = contrast_weights(g, y);
  for (std::size_t k = 0; k < g.pairs().size(); ++k) {
    const auto [s, t] = g.pairs()[k];
    const bool across = (s % 6 >= 3) != (t % 6 >= 3);
    if (across) EXPECT_LT(r.weights.pairs[k], 0.01) << k;
    else EXPECT_EQ(r.weights.pairs[k], 1.0) << k;
  }
}

TEST(ContrastWeights, BadInputThrows) {
  EXPECT_THROW(contrast_weights(small_graph(), Eigen::MatrixXd::Zero(3, 1)), Error);
  EXPECT_THROW(contrast_weights(small_graph(), Eigen::MatrixXd::Zero(4, 0)), Error);
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(4, 1);
  y(2, 0) = std::nan("");
  EXPECT_THROW(contrast_weights(small_graph(), y), Error);
  EXPECT_THROW(contrast_weights(small_graph(), Eigen::MatrixXd::Zero(4, 1), {.sigma = -1.0}), Error);
}

TEST(CliqueWeightFile, PairsThenTriplesWithComments) {
  const CliqueWeights w = read_clique_weight_data("# weights\n0.5\n\n2\n# the triple\n  0\n", "w.txt", small_graph());
  EXPECT_EQ(w.pairs, (std::vector<double>{0.5, 2.0}));
  EXPECT_EQ(w.triples, (std::vector<double>{0.0}));
}

TEST(CliqueWeightFile, BadRowsNameFileAndLine) {
  const SiteGraph g = small_graph();
  EXPECT_CONTAINS(test::error_of([&] { read_clique_weight_data("1\n# c\n-0.5\n1\n", "w.txt", g); }),
                  "w.txt:3: weight -0.5 is negative");
  EXPECT_CONTAINS(test::error_of([&] { read_clique_weight_data("1\nx\n1\n", "w.txt", g); }), "w.txt:2:");
  EXPECT_CONTAINS(test::error_of([&] { read_clique_weight_data("1\ninf\n1\n", "w.txt", g); }), "w.txt:2:");
  EXPECT_CONTAINS(test::error_of([&] { read_clique_weight_data("1\n1\n", "w.txt", g); }),
                  "w.txt: 2 rows, expected 3");
  EXPECT_CONTAINS(test::error_of([&] { read_clique_weight_data("1 2\n1 2\n1 2\n", "w.txt", g); }),
                  "w.txt:1: 2 values");
  test::TempDir dir;
  EXPECT_CONTAINS(test::error_of([&] { read_clique_weights(dir / "missing.txt", g); }), "missing.txt: cannot open");
  const std::string p = dir.write("w.txt", "1\n2\n3\n");
  EXPECT_EQ(read_clique_weights(p, g).triples, (std::vector<double>{3.0}));
}

TEST(ContrastWeights, PutTheTwoLabelBoundaryWhereTheObservationsJump) {
  // A 40 x 10 image, a ramp of 0.025 per column with a jump of 0.1 more
  // between columns 27 and 28: the two clusters of the values split near the
  // middle of their range (column ~22), not at the jump, so the uniform prior
  // (every vertical cut of the same cost) leaves the boundary there; contrast
  // weights make the jump the cheap cut. β₂ is fixed so that only the weights differ.
  const std::size_t w = 40, h = 10, jump = 28;
  const SiteGraph g = grid_site_graph(w, h);
  Eigen::MatrixXd y(static_cast<Eigen::Index>(w * h), 1);
  for (std::size_t i = 0; i < w * h; ++i) y(static_cast<Eigen::Index>(i), 0) = 0.025 * (i % w) + (i % w >= jump ? 0.1 : 0);
  LabelOptions o;
  o.labels = 2;
  o.estimation.beta2 = 10.0;
  // The columns where the labels change, row by row.
  const auto boundary_columns = [&](const SiteGraph& graph) {
    const LabelResult r = label(graph, y, o);
    std::set<std::size_t> columns;
    for (std::size_t row = 0; row < h; ++row)
      for (std::size_t x = 1; x < w; ++x)
        if (r.labels[row * w + x] != r.labels[row * w + x - 1]) columns.insert(x);
    return columns;
  };
  const std::set<std::size_t> uniform = boundary_columns(g);
  const ContrastWeightResult c = contrast_weights(g, y);
  const std::set<std::size_t> contrast = boundary_columns(g.with_weights(c.weights.pairs, c.weights.triples));
  EXPECT_EQ(contrast, std::set<std::size_t>{jump});
  ASSERT_EQ(uniform.size(), 1u);
  EXPECT_LE(*uniform.begin(), jump - 3);
}
