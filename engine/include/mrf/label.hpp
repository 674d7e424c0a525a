// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file label.hpp
/// Algorithm 1 of Lavoué & Wolf 2008, end to end on any site graph:
/// k-means → label filter → parameter estimation → MAP optimization.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <mrf/enum_names.hpp>
#include <mrf/estimate.hpp>
#include <mrf/estimate_model.hpp>
#include <mrf/optimize.hpp>
#include <mrf/kmeans.hpp>
#include <mrf/label_filter.hpp>
#include <mrf/marginals.hpp>
#include <mrf/mixture.hpp>
#include <mrf/model.hpp>
#include <mrf/site_graph.hpp>
#include <mrf/site_order.hpp>
#include <mrf/smooth_observations.hpp>

namespace mrf {

/// Which labelling the pipeline returns.
enum class Decision {
  /// The optimizer's labelling: the maximum a posteriori (lowest U).
  map,
  /// The maximiser of the posterior marginals (marginals.hpp): at each site
  /// the label of largest P(x_s = l | y), which minimises the expected number
  /// of wrong sites.
  mpm,
};

/// The names of the decisions, with a phrase of help each.
inline constexpr std::array<EnumName<Decision>, 2> decision_names{{
    {Decision::map, "map", "the optimizer's lowest-energy labelling"},
    {Decision::mpm, "mpm", "at each site the label of largest posterior marginal, by Gibbs sampling"},
}};

/// "map" or "mpm".
constexpr std::string_view to_string(Decision d) { return enum_name(decision_names, d); }
/// Parses "map" or "mpm"; throws mrf::Error otherwise.
inline Decision parse_decision(std::string_view name) { return parse_enum(decision_names, name, "decision"); }

/// The settings of Algorithm 1. The defaults are those of `meshmrf label`
/// without options (the best labelling the model allows: spatial estimation,
/// an exact or α-expansion cut); LabelOptions::paper() gives the paper's.
struct LabelOptions {
  /// The paper's exact settings (the command line's `--preset paper`): §6's
  /// estimation, simulated annealing without polish, eq. (12) as printed;
  /// every other field at its default.
  static LabelOptions paper();

  /// Number of labels C (the paper's only required parameter), 1 ≤ C ≤ min(255, n).
  int labels = 2;
  /// Master seed: k-means and annealing seeds are derived from it.
  std::uint64_t seed = 0;
  /// Observation energy convention (see ObservationEnergy).
  ObservationEnergy observation = ObservationEnergy::nll;
  /// Label filter passes after k-means (paper: one median filtering).
  int filter_passes = 1;
  /// Filter rule; unset = median for scalar observations, majority when d > 1.
  std::optional<FilterRule> filter;
  /// Lloyd iterations of the initial k-means at most.
  int kmeans_iterations = 100;
  /// k-means++ runs of the initial k-means (KMeansOptions::restarts): the one
  /// of lowest within-cluster sum of squares starts the labelling.
  int kmeans_restarts = 8;
  /// Passes of neighbour averaging of the observations before k-means
  /// (y_s ← (y_s + Σ_t y_t) / (1 + deg s), synchronous; 0 = k-means on the raw
  /// observations, as the paper). Only the initial clustering sees the averaged
  /// values; every estimate and the labelling use the raw observations.
  /// Unset: 0 for paper, ice and em (the paper's k-means on the raw values), 2 for spatial.
  /// When the averaged values have fewer than C distinct rows (a tiny or
  /// nearly constant graph), k-means runs on the raw observations (warning).
  std::optional<int> smoothing_passes;
  /// The estimation strategy (default Estimation::automatic = spatial), its
  /// estimators' settings, caller-given α, β, β₂, and the rounds of ice and spatial.
  EstimationOptions estimation;
  /// The mixture EM of Estimation::em (its seed is ignored: the k-means labels of `seed` start it).
  MixtureOptions mixture;
  /// The MAP optimizer and its schedule; the schedule's seed is replaced by one
  /// derived from `seed`, and its threads (default 0 = all cores; the result
  /// does not depend on it) also run k-means, the filter and the energy.
  /// Default: Optimizer::automatic (exact for C ≤ 2, expansion for C > 2).
  OptimizeOptions optimizer{.method = Optimizer::automatic, .schedule = {.threads = 0}};
  /// Also bound the minimum of U from below to certify the result, for any C:
  /// the exact minimum by one cut where C ≤ 2 and β, β₂ ≥ 0, else the bound of
  /// TRW-S (optimizer.trws's settings; the optimizer's own bound when it was
  /// trws). The labelling is the same with and without it.
  bool certify = false;
  /// Where the stages keep the sites (site_order.hpp): automatic renumbers a
  /// large graph whose neighbours are far apart in the input breadth first, so
  /// that every sweep reads nearby memory. Every per-site result is given in
  /// the input's order whatever the choice; the labelling made depends on it
  /// as on the seed (the random draws of k-means and annealing follow the
  /// order), except where the optimum does not depend on the order (the exact
  /// cut of C ≤ 2).
  SiteOrder site_order = SiteOrder::automatic;
  /// The labelling returned: the MAP labelling, or the MPM one from the
  /// posterior marginals of the final model, sampled from the MAP labelling.
  Decision decision = Decision::map;
  /// Also estimate the posterior marginals (with Decision::map) and give each
  /// site's confidence, the marginal of its label (LabelResult::confidence).
  bool confidence = false;
  /// The sampler of the marginals (decision mpm or confidence); its seed is
  /// derived from `seed` and its threads are the optimizer's.
  MarginalOptions marginals;
  /// Sample the marginals with β, β₂ divided by LabelResult::beta_scale, the
  /// spatial estimate before the island bound raised it (the MAP labelling
  /// keeps the raised β): on the planted suite the confidence is then
  /// calibrated (sites of confidence ≥ 0.9 right 99.2 % of the time, against
  /// 98.6 % with the raised β) at the same accuracy (docs/benchmarks.md).
  bool marginal_beta_unscaled = true;
  /// The gap at which certify's TRW-S run stops: (U_final − bound) ≤
  /// certify_tolerance · max(|U_final|, n), 0.1 % or 10⁻³ per site
  /// (docs/benchmarks.md §13); its other settings are optimizer.trws's.
  double certify_tolerance = 1e-3;
  /// Called when a stage starts: "kmeans", "mixture" (em only), "filter", "estimate", then the name of the
  /// optimizer that runs (to_string of the resolved method: "exact", "expansion", "anneal", "gibbs", "icm",
  /// "trws"), "certify", "marginals".
  std::function<void(std::string_view stage)> on_stage;
};

/// Wall-clock seconds of each stage ("anneal" is the optimizer, whichever it is).
struct StageSeconds {
  double kmeans = 0, mixture = 0, filter = 0, estimate = 0, anneal = 0, certify = 0;
  double marginals = 0;
  /// Renumbering the sites (SiteOrder::breadth_first) and back.
  double order = 0;
};

struct LabelResult {
  /// n final labels (the MAP estimate).
  Labelling labels;
  /// n labels after k-means, and after the filter.
  Labelling kmeans_labels, filtered_labels;
  /// The model used by the annealing (estimated, or overridden).
  Model model;
  /// Details of the estimation of α, β that produced `model` (Derin–Elliott or
  /// pseudo-likelihood; for ICE, that of the last re-estimation used).
  PriorEstimate prior;
  /// U at T = 1 with `model`: of the k-means labels, of the labels the
  /// optimizer that gave the result started from, of the final labels, and after each sweep.
  double kmeans_energy = 0, start_energy = 0, final_energy = 0;
  std::vector<double> trace;
  /// Empty when the optimizer's labelling is the result; "start" when it reached
  /// nothing below the labels it started from, which are the result; "kmeans"
  /// when the k-means labels are below both, and the result.
  std::string kept_start;
  /// The initial k-means: runs made, the one kept (0-based) and its
  /// within-cluster sum of squares (KMeansResult).
  int kmeans_restarts = 1, kmeans_restart = 0;
  double kmeans_sum_of_squares = 0.0;
  /// With certify: the exact minimum of U where a cut gives it (C ≤ 2, β, β₂ ≥ 0).
  std::optional<double> optimum;
  /// With certify: a lower bound on min U (the optimum where known, else
  /// TRW-S's bound, at most final_energy), gap = (final − bound) / |final| and
  /// gap_per_site = (final − bound) / n. The optimum lies within the gap.
  std::optional<double> lower_bound, gap, gap_per_site;
  /// With certify by TRW-S: U of TRW-S's own labelling. Below final_energy, it
  /// is named in a warning but not returned (Optimizer::trws labels with TRW-S).
  std::optional<double> certify_energy;
  /// C entries: sites per final label.
  std::vector<std::size_t> label_counts;
  /// The decision that made `labels`; with decision mpm or confidence, the
  /// posterior marginals of `model` (empty otherwise), n entries of
  /// confidence (label_confidence of `labels`), the energy of the MAP
  /// labelling and the sites where the MPM labelling differs from it.
  Decision decision = Decision::map;
  Marginals marginals;
  std::vector<double> confidence;
  double map_energy = 0.0;
  std::size_t mpm_changes = 0;
  /// The β, β₂ the marginals were sampled with (LabelOptions::marginal_beta_unscaled).
  double marginal_beta = 0.0, marginal_beta2 = 0.0;
  StageSeconds seconds;
  /// The estimation strategy that ran (Estimation::automatic resolved).
  Estimation estimation = Estimation::spatial;
  /// The optimizer that ran (Optimizer::automatic resolved), and whether polished.
  Optimizer optimizer = Optimizer::anneal;
  bool polished = false;
  /// The order the stages ran the sites in (SiteOrder::automatic resolved).
  SiteOrder site_order = SiteOrder::input;
  /// Labellings made (1 for Estimation::paper and em; spatial: up to spatial_iterations).
  int estimation_iterations = 1;
  /// Neighbour-averaging passes before k-means (LabelOptions::smoothing_passes
  /// resolved; 0 when the averaged values had fewer than C distinct rows).
  int smoothing_passes = 0;
  /// The factor applied to the estimated β, β₂: for spatial, spatial_beta_scale
  /// times the island bound's factor (≥ 1); 1 for the other strategies.
  double beta_scale = 1.0;
  /// ICE: re-estimations of α, β made, and how many of them fell back to pseudo-likelihood.
  int prior_reestimations = 0, pseudo_likelihood_fallbacks = 0;
  /// em: EM iterations, whether EM converged, its log-likelihood and the C mixture weights.
  int mixture_iterations = 0;
  bool mixture_converged = false;
  double mixture_log_likelihood = 0.0;
  std::vector<double> mixture_weights;
  /// Estimation fallbacks, labels left empty, and other things a user should know.
  std::vector<std::string> warnings;
  /// False if the sweep callback stopped the annealing.
  bool completed = true;
};

/// The presets of LabelOptions, as `meshmrf --preset` names them.
enum class LabelPreset {
  /// LabelOptions{}.
  standard,
  /// LabelOptions::paper().
  paper,
};

inline constexpr std::array<EnumName<LabelPreset>, 2> label_preset_names{{
    {LabelPreset::standard, "default",
     "the best labelling the model allows: optimizer auto = exact for C <= 2, expansion for C > 2; estimation "
     "auto = spatial; see docs/benchmarks.md"},
    {LabelPreset::paper, "paper",
     "the paper's exact settings: simulated annealing without polish, observation energy of eq. 12 as printed, "
     "estimation once"},
}};

/// "default" or "paper".
constexpr std::string_view to_string(LabelPreset p) { return enum_name(label_preset_names, p); }
/// Parses a name of label_preset_names; throws mrf::Error otherwise.
inline LabelPreset parse_label_preset(std::string_view name) { return parse_enum(label_preset_names, name, "preset"); }
/// The options of a preset.
LabelOptions preset_options(LabelPreset preset);

/// "K of C labels are empty (a, b-c, …)" for the C per-label site counts
/// `counts`, naming the empty labels in runs; empty if every label has a site.
std::string empty_labels(const std::vector<std::size_t>& counts);

/// Runs Algorithm 1: its stages one after another (docs/algorithm.md): k-means
/// (on smooth_observations for spatial), fit_mixture (em), filter_labels,
/// estimate_model, optimize (then the rounds of ice), and minimize_exact or trws with certify.
/// \param graph        n sites and their cliques
/// Every label of the k-means start has a site (mrf::kmeans); the result never
/// has a higher energy than the optimizer's start or the k-means labels
/// (LabelResult::kept_start); labels the result leaves empty are named in its warnings.
/// \param observations n by d attribute matrix (d ≥ 1), finite
/// \throws mrf::Error on bad sizes, C out of range, non-finite observations
LabelResult label(const SiteGraph& graph, const Eigen::MatrixXd& observations, const LabelOptions& options = {});

}  // namespace mrf
