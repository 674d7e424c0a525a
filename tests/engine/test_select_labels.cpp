// SPDX-License-Identifier: GPL-3.0-or-later
// Automatic number of labels (mrf::select_labels) and the em / ice strategies of mrf::label.

#include <mrf/select_labels.hpp>

#include <algorithm>
#include <cstdio>
#include <numeric>

#include <gtest/gtest.h>

#include <mrf/regions.hpp>

#include <mrf/error.hpp>

#include "test_support.hpp"

using namespace mrf;

namespace {

// Vertical bands of a w by w torus mesh with the given widths (fractions summing to 1).
Labelling bands(int w, const std::vector<double>& widths) {
  Labelling truth(static_cast<std::size_t>(w) * w);
  for (std::size_t s = 0; s < truth.size(); ++s) {
    double x = (static_cast<double>(s % w) + 0.5) / w;
    std::size_t l = 0;
    while (l + 1 < widths.size() && x >= widths[l]) x -= widths[l], ++l;
    truth[s] = static_cast<Label>(l);
  }
  return truth;
}

LabelOptions cut_options() {
  LabelOptions o = test::paper_nll_options();
  o.optimizer.method = Optimizer::automatic;
  o.seed = 2;
  return o;
}

}  // namespace

class AutoLabels : public ::testing::TestWithParam<int> {};

TEST_P(AutoLabels, FindsTheTrueNumberOfBandsOnAnEasyCase) {
  const int C = GetParam(), w = 80;
  const Labelling truth = bands(w, std::vector<double>(static_cast<std::size_t>(C), 1.0 / C));
  std::vector<double> means;
  for (int l = 0; l < C; ++l) means.push_back(2.0 * l);  // Δμ/σ = 2
  const Eigen::MatrixXd y = test::planted_observations(truth, means, 1.0, 40 + C);
  SelectLabelsOptions sel;
  sel.min_labels = 2;
  sel.max_labels = 6;
  std::vector<int> seen;
  sel.on_candidate = [&](int k, double) { seen.push_back(k); };
  const SelectLabelsResult r = select_labels(test::torus_grid(w, w), y, cut_options(), sel);
  std::printf("true C = %d:", C);
  for (const LabelScore& s : r.scores) std::printf(" [C %d: %.1f]", s.labels, s.score);
  std::printf(" -> %d\n", r.chosen);
  EXPECT_EQ(r.chosen, C);
  ASSERT_EQ(r.scores.size(), 5u);
  EXPECT_EQ(seen, (std::vector<int>{2, 3, 4, 5, 6}));
  for (std::size_t i = 0; i < r.scores.size(); ++i) {
    EXPECT_EQ(r.scores[i].labels, static_cast<int>(i) + 2);
    if (r.scores[i].labels != C) EXPECT_GT(r.scores[i].score, r.scores[static_cast<std::size_t>(C - 2)].score);
  }
  EXPECT_EQ(r.result.model.labels(), C);
  EXPECT_GT(test::best_match_accuracy(r.result.labels, truth, C), 0.97);
}

INSTANTIATE_TEST_SUITE_P(Bands, AutoLabels, ::testing::Values(2, 3, 4));

TEST(AutoLabels, CertifiesAndSamplesOnlyTheChosenC) {
  const int w = 40;
  const Labelling truth = bands(w, {0.5, 0.5});
  const Eigen::MatrixXd y = test::planted_observations(truth, {0.0, 2.0}, 1.0, 7);
  const SiteGraph g = test::torus_grid(w, w);
  LabelOptions o = cut_options();
  SelectLabelsOptions sel;
  sel.min_labels = 2;
  sel.max_labels = 4;
  const SelectLabelsResult plain = select_labels(g, y, o, sel);
  int certified = 0, sampled = 0;
  o.certify = o.confidence = true;
  o.on_stage = [&](std::string_view stage) {
    certified += stage == "certify";
    sampled += stage == "marginals";
  };
  const SelectLabelsResult r = select_labels(g, y, o, sel);
  EXPECT_EQ(certified, 1);
  EXPECT_EQ(sampled, 1);
  EXPECT_EQ(r.chosen, plain.chosen);
  EXPECT_EQ(r.result.labels, plain.result.labels);  // the rerun makes the candidate's labelling
  ASSERT_EQ(r.scores.size(), plain.scores.size());
  for (std::size_t i = 0; i < r.scores.size(); ++i) EXPECT_EQ(r.scores[i].score, plain.scores[i].score);
  EXPECT_TRUE(r.result.lower_bound.has_value());
  EXPECT_EQ(r.result.confidence.size(), g.size());
}

TEST(AutoLabels, ScoreCountsParametersAndRejectsBadRanges) {
  const int w = 20;
  const SiteGraph g = test::torus_grid(w, w);
  const Labelling truth = bands(w, {0.5, 0.5});
  const Eigen::MatrixXd y = test::planted_observations(truth, {0.0, 3.0}, 1.0, 1);
  const LabelScore s = score_labelling(g, y, truth, 3, LabelCriterion::bic);
  EXPECT_EQ(s.labels, 3);
  EXPECT_EQ(s.labels_used, 2);                 // label 2 is empty
  EXPECT_EQ(s.parameters, 2 * 1 + 2 * 1 + 1 + 1);  // means, variances, one free α, β
  EXPECT_NEAR(s.score, -2.0 * s.log_likelihood + s.parameters * std::log(400.0), 1e-9);
  const LabelScore i = score_labelling(g, y, truth, 3, LabelCriterion::icl);
  EXPECT_LT(i.log_pseudo_likelihood, 0.0);
  EXPECT_NEAR(i.score, s.score - 2.0 * i.log_pseudo_likelihood, 1e-9);
  // A speckled labelling of the same two labels explains the field worse as an MRF.
  Labelling speckled = truth;
  for (std::size_t k = 0; k < speckled.size(); k += 7) speckled[k] = static_cast<Label>(1 - speckled[k]);
  EXPECT_LT(score_labelling(g, y, speckled, 2, LabelCriterion::icl).log_pseudo_likelihood,
            i.log_pseudo_likelihood - 20.0);
  // pl: the same PL; observations independent given the labels, so the
  // autoregression explains almost nothing more: ρ = 0 and the Gaussian law are
  // kept, per label a mean and a variance, as bic and icl.
  const LabelScore p = score_labelling(g, y, truth, 3, LabelCriterion::pl);
  EXPECT_EQ(s.log_observation_pseudo_likelihood, 0.0);
  EXPECT_EQ(p.log_pseudo_likelihood, i.log_pseudo_likelihood);
  EXPECT_EQ(p.log_likelihood, s.log_likelihood);
  EXPECT_GE(p.log_observation_pseudo_likelihood, s.log_likelihood);
  EXPECT_LT(p.log_observation_pseudo_likelihood, s.log_likelihood + 5.0);
  EXPECT_EQ(p.parameters, s.parameters);
  EXPECT_NEAR(p.score, -2.0 * (p.log_observation_pseudo_likelihood + p.log_pseudo_likelihood) +
                           p.parameters * std::log(400.0), 1e-9);
  EXPECT_EQ(parse_label_criterion("pl"), LabelCriterion::pl);
  EXPECT_EQ(SelectLabelsOptions{}.criterion, LabelCriterion::pl);

  for (auto [lo, hi] : {std::pair{0, 3}, std::pair{3, 2}, std::pair{2, 256}}) {
    SelectLabelsOptions sel;
    sel.min_labels = lo, sel.max_labels = hi;
    EXPECT_THROW(select_labels(g, y, cut_options(), sel), Error) << lo << ":" << hi;
  }
  // Three distinct values: C = 4.. are skipped with a warning, C = 2, 3 tried.
  Eigen::MatrixXd few(400, 1);
  for (Eigen::Index s = 0; s < 400; ++s) few(s, 0) = static_cast<double>(s % 3);
  SelectLabelsOptions sel;
  sel.max_labels = 5;
  const SelectLabelsResult r = select_labels(g, few, cut_options(), sel);
  EXPECT_EQ(r.scores.size(), 2u);
  EXPECT_TRUE(std::any_of(r.warnings.begin(), r.warnings.end(),
                          [](const std::string& w) { return w.find("4 to 5 not tried") != std::string::npos; }))
      << (r.warnings.empty() ? std::string() : r.warnings.front());
}

namespace {

// A w by w torus grid field y_s = f(column, row of s) + N(0, noise²).
template <class F>
Eigen::MatrixXd grid_field(int w, F f, double noise, std::uint64_t seed) {
  const Eigen::MatrixXd e = test::planted_observations(Labelling(static_cast<std::size_t>(w) * w, 0), {0.0}, noise, seed);
  Eigen::MatrixXd y(e.rows(), 1);
  for (Eigen::Index s = 0; s < y.rows(); ++s) y(s, 0) = f(static_cast<int>(s % w), static_cast<int>(s / w)) + e(s, 0);
  return y;
}

int chosen_by(LabelCriterion c, const SiteGraph& g, const Eigen::MatrixXd& y, int lo, int hi) {
  SelectLabelsOptions sel;
  sel.min_labels = lo, sel.max_labels = hi;
  sel.criterion = c;
  const SelectLabelsResult r = select_labels(g, y, cut_options(), sel);
  std::printf("  %s:", std::string(to_string(c)).c_str());
  for (const LabelScore& s : r.scores) std::printf(" [C %d: %.1f]", s.labels, s.score);
  std::printf(" -> %d\n", r.chosen);
  return r.chosen;
}

}  // namespace

// A smooth, skewed, unimodal field with no jump (exp of a smooth wave): one
// region of one kind. icl (observations independent given the labels) keeps
// adding labels that cut it into coherent bands of value; pl (the default)
// predicts each site from its same-label neighbours and keeps C ≤ 2.
TEST(AutoLabels, SmoothSkewedFieldGetsFewLabels) {
  const int w = 60;
  const double k = 2.0 * std::acos(-1.0) / w;
  const Eigen::MatrixXd y =
      grid_field(w, [k](int i, int j) { return std::exp(std::sin(k * i) + std::cos(k * j)); }, 0.05, 3);
  const SiteGraph g = test::torus_grid(w, w);
  SelectLabelsOptions sel;
  sel.min_labels = 1, sel.max_labels = 6;
  const SelectLabelsResult r = select_labels(g, y, cut_options(), sel);
  EXPECT_LE(r.chosen, 2);
  EXPECT_EQ(chosen_by(LabelCriterion::pl, g, y, 1, 6), r.chosen);
  EXPECT_GT(chosen_by(LabelCriterion::icl, g, y, 1, 6), 3);  // what pl is for
}

// Three bands 3 apart, each with the same smooth wave of amplitude 1 along the
// bands and little noise: piecewise smooth, three regions. pl finds the three
// where the field jumps; icl also cuts the wave into bands of value.
TEST(AutoLabels, PiecewiseSmoothBandsGetTheirNumber) {
  const int w = 60;
  const Labelling truth = bands(w, {1.0 / 3, 1.0 / 3, 1.0 / 3});
  const double k = 2.0 * std::acos(-1.0) / w;
  const Eigen::MatrixXd y = grid_field(
      w, [&](int i, int j) { return 3.0 * truth[static_cast<std::size_t>(j * w + i)] + std::sin(k * j); }, 0.2, 4);
  const SiteGraph g = test::torus_grid(w, w);
  SelectLabelsOptions sel;
  sel.min_labels = 2, sel.max_labels = 6;
  const SelectLabelsResult r = select_labels(g, y, cut_options(), sel);
  EXPECT_EQ(r.chosen, 3);
  EXPECT_GT(test::best_match_accuracy(r.result.labels, truth, 3), 0.97);
  chosen_by(LabelCriterion::icl, g, y, 2, 6);
}

// A collapse to one label: two regions of about 3 : 1 at Δμ/σ = 1. The
// default strategy of the command line (automatic estimation = spatial,
// automatic optimizer = exact cut) must keep both labels and find the boundary;
// so must em.
TEST(Collapse, UnbalancedTwoRegionsKeepBothLabels) {
  const int w = 100;
  const Labelling truth = bands(w, {0.75, 0.25});
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Eigen::MatrixXd y = test::planted_observations(truth, {0.0, 1.0}, 1.0, 300 + seed);
    LabelOptions o = cut_options();
    o.seed = seed;
    o.estimation.strategy = Estimation::automatic;
    const LabelResult r = label(test::torus_grid(w, w), y, o);
    EXPECT_EQ(r.estimation, Estimation::spatial);
    LabelOptions em = o;
    em.estimation.strategy = Estimation::em;
    const LabelResult e = label(test::torus_grid(w, w), y, em);
    EXPECT_GT(std::min(e.label_counts[0], e.label_counts[1]), truth.size() / 8);
    EXPECT_GT(test::best_match_accuracy(e.labels, truth, 2), 0.95);
    LabelOptions paper = o;
    paper.estimation.strategy = Estimation::paper;
    const LabelResult p = label(test::torus_grid(w, w), y, paper);
    std::printf("  paper estimation: counts %zu/%zu, accuracy %.4f, beta %.3f, alpha %.3f %.3f\n", p.label_counts[0],
                p.label_counts[1], test::best_match_accuracy(p.labels, truth, 2), p.model.beta, p.model.alpha[0],
                p.model.alpha[1]);
    const double acc = test::best_match_accuracy(r.labels, truth, 2);
    std::printf("3:1, dmu/sigma 1, seed %d: counts %zu/%zu, accuracy %.4f, beta %.3f, alpha %.3f %.3f\n",
                static_cast<int>(seed), r.label_counts[0], r.label_counts[1], acc, r.model.beta, r.model.alpha[0],
                r.model.alpha[1]);
    EXPECT_GT(std::min(r.label_counts[0], r.label_counts[1]), truth.size() / 8);
    EXPECT_GT(acc, 0.95);
  }
}

TEST(Strategies, EmAndIceReportTheirIterationsAndParameters) {
  const int w = 60;
  const SiteGraph g = test::torus_grid(w, w);
  const Labelling truth = bands(w, {0.5, 0.3, 0.2});
  const Eigen::MatrixXd y = test::planted_observations(truth, {0.0, 1.5, 3.0}, 1.0, 9);
  LabelOptions o = cut_options();
  o.labels = 3;
  o.estimation.strategy = Estimation::em;
  const LabelResult em = label(g, y, o);
  EXPECT_GT(em.mixture_iterations, 0);
  EXPECT_EQ(em.prior.method, PriorMethod::pseudo_likelihood);
  ASSERT_EQ(em.mixture_weights.size(), 3u);
  for (int l = 0; l < 3; ++l) EXPECT_NEAR(em.model.alpha[l], -std::log(em.mixture_weights[l]), 1e-12);
  EXPECT_GT(em.model.beta, 0.0);
  EXPECT_GT(test::best_match_accuracy(em.labels, truth, 3), 0.95);

  o.estimation.strategy = Estimation::ice;
  const LabelResult ice = label(g, y, o);
  EXPECT_GE(ice.estimation_iterations, 2);
  EXPECT_GE(ice.prior_reestimations, ice.estimation_iterations - 1);
  // A MAP labelling is too smooth for Derin–Elliott: pseudo-likelihood took over, with a warning.
  if (ice.pseudo_likelihood_fallbacks > 0) {
    EXPECT_TRUE(std::any_of(ice.warnings.begin(), ice.warnings.end(),
                            [](const std::string& s) { return s.find("pseudo-likelihood") != std::string::npos; }));
  }
  EXPECT_GT(test::best_match_accuracy(ice.labels, truth, 3), 0.95);
  EXPECT_EQ(parse_estimation("em"), Estimation::em);
  EXPECT_EQ(to_string(Estimation::ice), "ice");
  EXPECT_THROW(parse_estimation("mle"), Error);
}

namespace {

// Two equal bands on a w by w torus grid, observations 0 and Δμ plus unit noise.
struct TwoBands {
  SiteGraph graph;
  Labelling truth;
  Eigen::MatrixXd y;
  TwoBands(int w, double contrast, std::uint64_t seed)
      : graph(test::torus_grid(w, w)), truth(bands(w, {0.5, 0.5})),
        y(test::planted_observations(truth, {0.0, contrast}, 1.0, seed)) {}
};

LabelOptions spatial_without_island_bound() {
  LabelOptions o = cut_options();
  o.estimation.strategy = Estimation::spatial;
  o.estimation.spatial_island_bound = false;
  return o;
}

}  // namespace

// β of spatial = spatial_beta_scale × the pseudo-likelihood estimate on the
// filtered per-site classification (the same estimate for every scale).
TEST(Spatial, BetaIsTheScaledPseudoLikelihoodEstimate) {
  const TwoBands t(40, 1.0, 5);
  const SiteGraph& g = t.graph;
  const Eigen::MatrixXd& y = t.y;
  LabelOptions o = spatial_without_island_bound();
  o.estimation.spatial_beta_scale = 1.0;
  const double plain = label(g, y, o).model.beta;
  EXPECT_GT(plain, 0.0);
  o.estimation.spatial_beta_scale = 1.7;
  const LabelResult scaled = label(g, y, o);
  EXPECT_DOUBLE_EQ(scaled.model.beta, 1.7 * plain);
  EXPECT_EQ(scaled.beta_scale, 1.7);
  // Unset, the scale is 1: the plain estimate; the island bound, on unless
  // turned off, never lowers it.
  LabelOptions unset = cut_options();
  unset.estimation.strategy = Estimation::spatial;
  const LabelResult bounded = label(g, y, unset);
  EXPECT_GE(bounded.model.beta, plain);
  unset.estimation.spatial_island_bound = false;
  EXPECT_EQ(label(g, y, unset).model.beta, plain);
  for (double bad : {0.0, -1.0, std::nan("")}) {
    o.estimation.spatial_beta_scale = bad;
    EXPECT_THROW(label(g, y, o), Error) << bad;
  }
  // Other strategies ignore it.
  o.estimation.strategy = Estimation::paper;
  o.estimation.spatial_beta_scale = 1.0;
  const double paper = label(g, y, o).model.beta;
  o.estimation.spatial_beta_scale = 2.0;
  const LabelResult other = label(g, y, o);
  EXPECT_EQ(other.model.beta, paper);
  EXPECT_EQ(other.beta_scale, 1.0);
}

// The island bound: on a 40,000-site field of two bands at Δμ/σ = 2, the
// estimate's β leaves single sites of the other label inside the bands; the
// bound raises β until about one is expected, and the labelling then has
// (almost) only the true regions, at no loss of accuracy.
TEST(Spatial, IslandBoundRemovesSingleSiteIslands) {
  const TwoBands t(200, 2.0, 11);
  const SiteGraph& g = t.graph;
  const Labelling& truth = t.truth;
  const Eigen::MatrixXd& y = t.y;
  LabelOptions o = spatial_without_island_bound();
  const LabelResult off = label(g, y, o);
  o.estimation.spatial_island_bound = true;
  const LabelResult on = label(g, y, o);
  const std::size_t regions_off = find_regions(g, off.labels).count(), regions_on = find_regions(g, on.labels).count();
  const double acc_off = test::best_match_accuracy(off.labels, truth, 2), acc_on = test::best_match_accuracy(on.labels, truth, 2);
  std::printf("two bands, dmu/sigma 2, 40,000 sites: beta %.3f -> %.3f (x %.2f), regions %zu -> %zu, accuracy %.4f -> %.4f\n",
              off.model.beta, on.model.beta, on.beta_scale, regions_off, regions_on, acc_off, acc_on);
  EXPECT_EQ(off.beta_scale, 1.0);
  EXPECT_GT(on.beta_scale, 1.0);
  EXPECT_DOUBLE_EQ(on.model.beta, on.beta_scale * off.model.beta);
  EXPECT_GT(regions_off, 10u);  // the islands the bound is for
  EXPECT_LE(regions_on, 4u);    // two bands on a torus: 2 regions
  EXPECT_GE(acc_on, acc_off - 1e-3);
}

// Estimation::spatial on four unbalanced bands (widths 4 : 3 : 2 : 1) at
// Δμ/σ = 1: equal α and Gaussians from the smoothed k-means labels keep every
// band. With α = −ln(proportion) (the em strategy's α, given here) the narrow
// band is swallowed: the test fails if the spatial estimate goes back to
// proportion-based α.
TEST(Spatial, KeepsFourUnbalancedBandsAtLowContrast) {
  const int w = 80;
  const SiteGraph g = test::torus_grid(w, w);
  const Labelling truth = bands(w, {0.4, 0.3, 0.2, 0.1});
  const Eigen::MatrixXd y = test::planted_observations(truth, {0.0, 1.0, 2.0, 3.0}, 1.0, 77);
  LabelOptions o = cut_options();
  o.labels = 4;
  o.estimation.strategy = Estimation::spatial;
  const LabelResult r = label(g, y, o);
  EXPECT_EQ(r.estimation, Estimation::spatial);
  EXPECT_EQ(r.prior.method, PriorMethod::pseudo_likelihood);
  EXPECT_EQ(r.estimation_iterations, 1);
  for (int l = 0; l < 4; ++l) EXPECT_EQ(r.model.alpha[l], 1.0);
  EXPECT_GT(r.model.beta, 0.05);
  EXPECT_LT(r.model.beta, 1.0);
  const double acc = test::best_match_accuracy(r.labels, truth, 4);
  LabelOptions weighted = o;
  weighted.estimation.alpha = std::vector<double>{-std::log(0.4), -std::log(0.3), -std::log(0.2), -std::log(0.1)};
  const LabelResult p = label(g, y, weighted);
  const double acc_weighted = test::best_match_accuracy(p.labels, truth, 4);
  std::printf("4:3:2:1 bands, dmu/sigma 1: spatial accuracy %.4f (beta %.3f, counts %zu %zu %zu %zu); "
              "with alpha = -ln proportion %.4f\n",
              acc, r.model.beta, r.label_counts[0], r.label_counts[1], r.label_counts[2], r.label_counts[3],
              acc_weighted);
  EXPECT_GT(acc, 0.93);
  for (int l = 0; l < 4; ++l) EXPECT_GT(r.label_counts[l], truth.size() / 20) << l;
  EXPECT_GT(acc, acc_weighted);

  // ICE on the Gaussians: the Gaussians of the first labelling are not those
  // of k-means, so a second labelling is made; at most spatial_iterations;
  // capping the loop where it stopped gives the same labels; same seed, same labels.
  o.estimation.spatial_iterations = 3;
  const LabelResult ice = label(g, y, o);
  EXPECT_GE(ice.estimation_iterations, 2);
  EXPECT_LE(ice.estimation_iterations, 3);
  EXPECT_EQ(label(g, y, o).labels, ice.labels);
  LabelOptions capped = o;
  capped.estimation.spatial_iterations = ice.estimation_iterations;
  EXPECT_EQ(label(g, y, capped).labels, ice.labels);
  EXPECT_NE(ice.model.gaussians[0].mean, r.model.gaussians[0].mean);
  EXPECT_GT(test::best_match_accuracy(ice.labels, truth, 4), 0.93);
  o.estimation.spatial_iterations = 0;
  EXPECT_THROW(label(g, y, o), Error);

  // The automatic strategy is spatial; smoothing can be turned off (k-means on raw values).
  o.estimation.spatial_iterations = 1;
  o.estimation.strategy = Estimation::automatic;
  EXPECT_EQ(label(g, y, o).estimation, Estimation::spatial);
  o.smoothing_passes = 0;
  EXPECT_NO_THROW(label(g, y, o));
  o.smoothing_passes = -1;
  EXPECT_THROW(label(g, y, o), Error);
  // C is bounded by the distinct raw values, not by those of the averaged ones.
  o.smoothing_passes.reset();
  Eigen::MatrixXd three(static_cast<Eigen::Index>(g.size()), 1);
  for (Eigen::Index s = 0; s < three.rows(); ++s) three(s, 0) = static_cast<double>(s % 3);
  try {
    label(g, three, o);
    ADD_FAILURE() << "4 labels on 3 distinct values must throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the 3 distinct attribute values"), std::string::npos) << e.what();
  }
  EXPECT_EQ(parse_estimation("spatial"), Estimation::spatial);
  EXPECT_EQ(to_string(Estimation::spatial), "spatial");
}
