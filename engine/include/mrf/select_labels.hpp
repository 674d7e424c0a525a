// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file select_labels.hpp
/// Automatic choice of the number of labels C: run the labelling for every C of
/// a range and keep the one of best information criterion.

#include <array>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <mrf/enum_names.hpp>
#include <mrf/label.hpp>
#include <mrf/site_graph.hpp>

namespace mrf {

/// The information criterion that scores a labelling (lower is better).
enum class LabelCriterion {
  /// BIC of the observation likelihood of the labelling:
  /// −2 Σ_s ln N(y_s; μ_{x_s}, Σ_{x_s}) + k ln n, with μ_l, Σ_l the maximum-likelihood
  /// Gaussians of the final labels (plus the variance floor).
  bic,
  /// ICL-style: the BIC above plus −2 ln PL(x), the MRF prior of the labelling
  /// approximated by its pseudo-likelihood Σ_s ln P(x_s | x_Ns) at the α, β, β₂
  /// that maximise it for this labelling (estimate_prior_mpl). A label that splits
  /// a region by value (speckle) pays for its incoherence; a label that follows a
  /// spatially coherent region does not.
  icl,
  /// icl with the observation term made spatial and robust: −2 (L_ar + PL) + k ln n,
  /// with L_ar = Σ_s ln p(y_s | y of the same-label neighbours of s, x) the
  /// pseudo-likelihood of the observations under a first-order autoregression
  /// within each label, its residuals Gaussian or Laplace per label
  /// (LabelScore::log_observation_pseudo_likelihood). bic and icl take the
  /// observations of a label as independent Gaussians given the labels; on a
  /// spatially smooth field that is not a Gaussian mixture they reward every extra
  /// label that cuts the field into bands of value, and the bands are coherent, so
  /// PL does not object. Here a site is predicted from its neighbours: a band of a
  /// smooth field predicts no better than the whole field did, while a label that
  /// follows a jump of the field, or a region of other roughness, removes the large
  /// residuals there. The Laplace law keeps the few large residuals of a
  /// heavy-tailed field (the shape diameter's, on the benchmark meshes) from
  /// inflating a label's spread, which would reward labels that isolate them.
  /// Each label keeps the Gaussian or the Laplace law, and the field ρ = 0 or
  /// the fitted ρ, by BIC: with observations independent and Gaussian given the
  /// labels (the planted model) that is mostly ρ = 0 and the Gaussians, and
  /// there pl is icl.
  pl,
};

/// The names of the criteria.
inline constexpr std::array<EnumName<LabelCriterion>, 3> label_criterion_names{{
    {LabelCriterion::bic, "bic", "BIC of the observation likelihood"},
    {LabelCriterion::icl, "icl", "BIC plus the pseudo-likelihood of the labelling's prior"},
    {LabelCriterion::pl, "pl",
     "icl with the observations autoregressive within a label, Gaussian or Laplace residuals"},
}};

/// "bic", "icl" or "pl".
constexpr std::string_view to_string(LabelCriterion c) { return enum_name(label_criterion_names, c); }
/// Parses a name of label_criterion_names; throws mrf::Error otherwise.
inline LabelCriterion parse_label_criterion(std::string_view name) {
  return parse_enum(label_criterion_names, name, "label criterion");
}

struct SelectLabelsOptions {
  /// The range of C tried, min_labels ≤ C ≤ max_labels (1 ≤ min ≤ max ≤ 255).
  /// C above the number of sites or of distinct observation rows is skipped, and
  /// so is a C whose labelling fails (mrf::Error; warning with its message).
  int min_labels = 2, max_labels = 8;
  /// The score minimised (pl: as icl on the planted suite, docs/benchmarks.md §3.3,
  /// without choosing the top of the range on every real field).
  LabelCriterion criterion = LabelCriterion::pl;
  /// Called after each C is scored (progress; optional).
  std::function<void(int labels, double score)> on_candidate;
};

/// The score of one C.
struct LabelScore {
  /// C asked for, and the labels the final labelling actually uses.
  int labels = 0, labels_used = 0;
  /// Σ_s ln N(y_s; μ_{x_s}, Σ_{x_s}) (maximum-likelihood Gaussians of the labels).
  double log_likelihood = 0.0;
  /// Σ_s ln P(x_s | x_Ns) at the maximum-pseudo-likelihood α, β of the labelling
  /// (used by icl only, always reported; 0 when one label is used).
  double log_pseudo_likelihood = 0.0;
  /// pl only (0 otherwise): Σ_s ln p_l(r_s), l = x_s, of the residual
  /// r_s = (y_s − μ_l) − ρ (m_s − μ_l) of the autoregression on the same-label
  /// neighbours: μ_l the label's mean, m_s the mean of y over the neighbours of s
  /// labelled l (μ_l if s has none), ρ ∈ [0, 1] the least-squares slope over all
  /// sites or 0; p_l the ML Gaussian of the label's residuals (full covariance) or
  /// the ML product of one Laplace law per coordinate (median, mean absolute
  /// deviation), each floored as estimate_gaussians relative to what it describes
  /// (y for ρ = 0, then the Gaussians are icl's; the residuals for the fitted ρ).
  /// Per label the law, then ρ = 0 or the fitted ρ, of larger ln-likelihood − ½ k ln n.
  double log_observation_pseudo_likelihood = 0.0;
  /// Free parameters k: C_used·d (means) + C_used·d(d+1)/2 (covariances) +
  /// (C_used − 1) (α) + one per clique kind the graph has (β, β₂); for pl, those
  /// of the laws kept (Gaussian d + d(d+1)/2, Laplace 2d, per label) and 1 for a
  /// fitted ρ, in place of the means and covariances.
  int parameters = 0;
  /// The criterion's value (lower is better).
  double score = 0.0;
  /// select_labels: why this C could not be chosen ("1 of 4 labels is empty (3)"),
  /// or empty when it competed.
  std::string excluded;
};

struct SelectLabelsResult {
  /// One entry per C labelled, in increasing C.
  std::vector<LabelScore> scores;
  /// The C of lowest score among those whose labelling uses all C labels (ties: the
  /// smaller C); a labelling with empty labels is one with fewer labels, already
  /// tried at its own C (LabelScore::excluded says so). Only if no C uses all its
  /// labels, the lowest score overall.
  int chosen = 0;
  /// The labelling made with the chosen C.
  LabelResult result;
  /// C values of the range that could not be tried, and why.
  std::vector<std::string> warnings;
};

/// Scores one labelling. Labels that no site carries are dropped first. With
/// L = Σ_s ln N(y_s; μ̂_{x_s}, Σ̂_{x_s}) (maximum-likelihood Gaussians of the labels, plus
/// the floor) and PL = max over α, β, β₂ of Σ_s ln P(x_s | x_Ns) (estimate_prior_mpl):
/// bic = −2 L + k ln n, icl = −2 (L + PL) + k ln n, pl = −2 (L_ar + PL) + k ln n
/// (L_ar as LabelScore::log_observation_pseudo_likelihood, k as LabelScore::parameters).
/// \param labels       n labels, each < C
/// \param observations n by d matrix
/// \throws mrf::Error on mismatched sizes or labels out of range
LabelScore score_labelling(const SiteGraph& graph, const Eigen::MatrixXd& observations, const Labelling& labels,
                           int C, LabelCriterion criterion, const GaussianOptions& gaussian = {});

/// Runs label(graph, observations, options with labels = C) for every C of the
/// range, scores each final labelling (score_labelling) and returns the best
/// (SelectLabelsResult::chosen). The candidates are the MAP labellings, without
/// certify or posterior marginals; when options ask for those (certify,
/// confidence, Decision::mpm), label runs once more for the chosen C with the
/// options as given.
/// options.labels is ignored; options.alpha, if set, must be empty (it depends on C).
/// \throws mrf::Error on a bad range, a given alpha, or when no C of the range can
///         be labelled (the error of the first C tried)
SelectLabelsResult select_labels(const SiteGraph& graph, const Eigen::MatrixXd& observations,
                                 const LabelOptions& options, const SelectLabelsOptions& selection = {});

}  // namespace mrf
