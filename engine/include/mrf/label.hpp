// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file label.hpp
/// Algorithm 1 of Lavoué & Wolf 2008, end to end on any site graph:
/// k-means → label filter → parameter estimation → simulated annealing.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <mrf/optimize.hpp>
#include <mrf/estimate.hpp>
#include <mrf/kmeans.hpp>
#include <mrf/label_filter.hpp>
#include <mrf/mixture.hpp>
#include <mrf/model.hpp>
#include <mrf/site_graph.hpp>

namespace mrf {

/// How the model parameters are obtained (docs/algorithm.md, "Estimation strategies").
enum class Estimation {
  /// §6 of the paper: once, from the median-filtered k-means labels
  /// (Gaussians by maximum likelihood, α and β by Derin–Elliott).
  paper,
  /// Iterated conditional estimation: after the first (paper) labelling, the
  /// Gaussians (maximum likelihood) and α, β are re-estimated from the current
  /// labels and the labelling redone, until at most ice_tolerance · n labels
  /// change or ice_max_iterations labellings were made. α, β come from
  /// Derin–Elliott, or from maximum pseudo-likelihood (estimate_prior_mpl) when
  /// Derin–Elliott finds no usable set of equations on the labelling (typical of a
  /// smooth MAP labelling). If a re-estimated model empties a label that the
  /// previous labelling used, the previous labelling and model are kept (warning).
  ice,
  /// Gaussian-mixture EM on the observations (fit_mixture, started from the
  /// k-means labels) gives μ_l, Σ_l and the weights w_l, with α_l = −ln w_l;
  /// the most probable component of each site, median-filtered, gives the field
  /// from which β (β₂) is estimated by maximum pseudo-likelihood with α held
  /// fixed; then one MRF labelling from that field.
  em,
  /// spatial, for every C: the most accurate strategy on the planted suite,
  /// and among those with the fewest spurious regions (docs/benchmarks.md §3),
  /// for every number of labels.
  automatic,
  /// Estimation from a spatially coherent start (docs/algorithm.md, "spatial"):
  /// k-means on neighbour-averaged observations (smoothing_passes, default 2)
  /// and the label filter give labels that follow regions, not value ranges;
  /// μ_l, Σ_l are the maximum-likelihood Gaussians of the raw observations on
  /// those labels; every α equals alpha1 (region sizes are left to the
  /// boundaries: α = −ln(proportion) makes a 4:1 pair collapse at Δμ/σ ≤ 1);
  /// β (β₂) by maximum pseudo-likelihood with α held, on the filtered per-site
  /// maximum-likelihood classification under those Gaussians. Then one MRF
  /// labelling; with spatial_iterations > 1, ICE on the Gaussians (re-estimated
  /// from each labelling, α and β kept) with the collapse guard of ice.
  spatial,
};

/// "paper", "ice", "em", "spatial" or "auto".
std::string_view to_string(Estimation e);
/// Parses a name of to_string; throws mrf::Error otherwise.
Estimation parse_estimation(std::string_view name);

struct LabelOptions {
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
  /// spatial: labellings made at most (the first included); each later one
  /// re-estimates the Gaussians from the previous labelling (α, β kept) and stops
  /// early when at most ice_tolerance · n labels change. 1 = no re-estimation
  /// (the planted suite shows no gain from more, docs/benchmarks.md §3).
  int spatial_iterations = 1;
  /// spatial: β (β₂) is this many times the pseudo-likelihood estimate (> 0;
  /// 1 = the estimate), before the island bound.
  double spatial_beta_scale = 1.0;
  /// spatial: raise β (β₂) further, if needed, until about one single-site
  /// island is expected in the whole graph: the estimate's β leaves islands at
  /// a rate per site, so their number grows with the mesh (docs/algorithm.md,
  /// "Island bound"; docs/benchmarks.md §3).
  bool spatial_island_bound = true;
  GaussianOptions gaussian;
  DerinElliottOptions derin_elliott;
  /// Maximum pseudo-likelihood: β of `em`, and α, β of `ice` when Derin–Elliott has no equations.
  PseudoLikelihoodOptions pseudo_likelihood;
  /// The mixture EM of `em` (its seed is ignored: the k-means labels of `seed` start it).
  MixtureOptions mixture;
  /// Caller-given parameters override the estimates.
  std::optional<double> beta, beta2;
  std::optional<std::vector<double>> alpha;
  Estimation estimation = Estimation::paper;
  /// ICE: labellings made at most (the first included).
  int ice_max_iterations = 10;
  /// ICE: stops when at most ice_tolerance · n labels changed in a round.
  double ice_tolerance = 1e-3;
  /// ICE: also re-estimate α, β (β₂) from each labelling (else only the Gaussians).
  bool ice_reestimate_prior = true;
  /// The MAP optimizer (default: the paper's annealing) and its schedule; the
  /// schedule's seed is replaced by one derived from `seed`. Unless the
  /// schedule's threads is 1, the Gaussians and the prior are also estimated
  /// concurrently on large graphs (same results).
  OptimizeOptions optimizer;
  /// Also compute the exact minimum of U (C ≤ 2, β ≥ 0) to certify the result.
  bool certify = false;
  /// Called when a stage starts: "kmeans", "mixture" (em only), "filter", "estimate", then the name of the
  /// optimizer that runs (to_string of the resolved method: "exact", "expansion", "anneal", "gibbs", "icm"),
  /// "certify".
  std::function<void(std::string_view stage)> on_stage;
};

/// Wall-clock seconds of each stage ("anneal" is the optimizer, whichever it is).
struct StageSeconds {
  double kmeans = 0, mixture = 0, filter = 0, estimate = 0, anneal = 0, certify = 0;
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
  /// With certify: the exact minimum of U, and (final − optimum) / |optimum|.
  std::optional<double> optimum, gap;
  /// C entries: sites per final label.
  std::vector<std::size_t> label_counts;
  StageSeconds seconds;
  /// The estimation strategy that ran (Estimation::automatic resolved).
  Estimation estimation = Estimation::paper;
  /// The optimizer that ran (Optimizer::automatic resolved), and whether polished.
  Optimizer optimizer = Optimizer::anneal;
  bool polished = false;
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

/// "K of C labels are empty (a, b-c, …)" for the C per-label site counts
/// `counts`, naming the empty labels in runs; empty if every label has a site.
std::string empty_labels(const std::vector<std::size_t>& counts);

/// Runs Algorithm 1.
/// \param graph        n sites and their cliques
/// Every label of the k-means start has a site (mrf::kmeans); the result never
/// has a higher energy than the optimizer's start or the k-means labels
/// (LabelResult::kept_start); labels the result leaves empty are named in its warnings.
/// \param observations n by d attribute matrix (d ≥ 1), finite
/// \throws mrf::Error on bad sizes, C out of range, non-finite observations
LabelResult label(const SiteGraph& graph, const Eigen::MatrixXd& observations, const LabelOptions& options = {});

}  // namespace mrf
