// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file estimate_model.hpp
/// The model (Gaussians, α, β, β₂) of a start labelling, by one of the
/// estimation strategies of docs/algorithm.md.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <mrf/enum_names.hpp>
#include <mrf/estimate.hpp>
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

/// The names of the strategies ("auto" for automatic), with a phrase of help each.
inline constexpr std::array<EnumName<Estimation>, 5> estimation_names{{
    {Estimation::automatic, "auto", "spatial, see docs/benchmarks.md"},
    {Estimation::paper, "paper", "once, from the filtered k-means labels, section 6"},
    {Estimation::ice, "ice",
     "re-estimate Gaussians, alpha and beta from each labelling and label again until stable; pseudo-likelihood "
     "where Derin-Elliott has no equations"},
    {Estimation::em, "em", "Gaussian-mixture EM for the Gaussians and alpha = -ln weight, beta by pseudo-likelihood"},
    {Estimation::spatial, "spatial",
     "k-means on twice neighbour-averaged values, Gaussians of those labels, equal alpha, beta by pseudo-likelihood "
     "raised to an island bound"},
}};

/// "auto", "paper", "ice", "em" or "spatial".
constexpr std::string_view to_string(Estimation e) { return enum_name(estimation_names, e); }
/// Parses a name of estimation_names; throws mrf::Error otherwise.
inline Estimation parse_estimation(std::string_view name) {
  return parse_enum(estimation_names, name, "estimation strategy");
}

/// The strategy that runs for `e`: Estimation::automatic is spatial, any other is itself.
constexpr Estimation resolve_estimation(Estimation e) { return e == Estimation::automatic ? Estimation::spatial : e; }

/// How the model is estimated: the strategy and the settings of its estimators.
/// mrf::label reads all of it (LabelOptions::estimation); estimate_model reads
/// all but the later rounds of ice and spatial (spatial_iterations, ice_*),
/// which mrf::label makes.
struct EstimationOptions {
  /// The strategy; Estimation::automatic runs spatial. For ice, estimate_model
  /// gives the first model, as paper does.
  Estimation strategy = Estimation::automatic;
  GaussianOptions gaussian;
  /// α, β of paper and ice.
  DerinElliottOptions derin_elliott;
  /// β of em and spatial (α held; `alpha` of these options is replaced), and
  /// α, β of ice when Derin–Elliott has no equations.
  PseudoLikelihoodOptions pseudo_likelihood;
  /// spatial: β (β₂) is this many times the pseudo-likelihood estimate (> 0;
  /// 1 = the estimate), before the island bound.
  double spatial_beta_scale = 1.0;
  /// spatial: raise β (β₂) further, if needed, until about one single-site
  /// island is expected in the whole graph: the estimate's β leaves islands at
  /// a rate per site, so their number grows with the mesh (docs/algorithm.md,
  /// "Island bound"; docs/benchmarks.md §3).
  bool spatial_island_bound = true;
  /// spatial: labellings made at most (the first included); each later one
  /// re-estimates the Gaussians from the previous labelling (α, β kept) and stops
  /// early when at most ice_tolerance · n labels change. 1 = no re-estimation
  /// (the planted suite shows no gain from more, docs/benchmarks.md §3).
  int spatial_iterations = 1;
  /// ice: labellings made at most (the first included).
  int ice_max_iterations = 10;
  /// ice (and spatial rounds): stop when at most ice_tolerance · n labels changed in a round.
  double ice_tolerance = 1e-3;
  /// ice: also re-estimate α, β (β₂) from each labelling (else only the Gaussians).
  bool ice_reestimate_prior = true;
  /// Caller-given parameters replace the estimates; a given α (C entries) is
  /// also the one held by the β estimate of em and spatial.
  std::optional<double> beta, beta2;
  std::optional<std::vector<double>> alpha;
};

/// What estimate_model takes from the pipeline around it rather than from the
/// user's settings.
struct EstimationInputs {
  /// The observation energy of the model returned.
  ObservationEnergy observation = ObservationEnergy::nll;
  /// spatial: the filter that made the start labels, applied again to the
  /// per-site classification whose β is estimated.
  FilterRule filter = FilterRule::median;
  int filter_passes = 1;
  /// em: the mixture fitted to the observations, whose μ_l, Σ_l and α_l = −ln w_l
  /// the model takes (required for em; not owned, read during the call only).
  const MixtureResult* mixture = nullptr;
  /// Threads of the filter and of spatial's per-site classification; 0 = all
  /// cores. The result does not depend on it.
  int threads = 1;
};

/// How the model was estimated.
struct EstimationReport {
  /// The estimate of α, β, β₂ (Derin–Elliott or pseudo-likelihood, before the
  /// caller's values replace any), with its warnings.
  PriorEstimate prior;
  /// spatial: spatial_beta_scale times the island bound's factor (≥ 1); 1 otherwise.
  double beta_scale = 1.0;
  /// Warnings of the Gaussian estimate (empty labels and the like).
  std::vector<std::string> warnings;
};

struct EstimatedModel {
  Model model;
  EstimationReport report;
};

/// Estimates the model of the start labelling `labels` by options.strategy.
/// \param graph        n sites and their cliques
/// \param observations n by d observations (d ≥ 1)
/// \param labels       n labels, each < C (the start of the labelling)
/// \param C            number of labels, 1 ≤ C ≤ n; a given options.alpha has C entries
/// \throws mrf::Error on bad sizes, em without a mixture, or as the estimators it calls
EstimatedModel estimate_model(const SiteGraph& graph, const Eigen::MatrixXd& observations, const Labelling& labels,
                              int C, const EstimationOptions& options = {}, const EstimationInputs& inputs = {});

/// The factor by which β, β₂ of a model with these Gaussians must grow so that
/// about one single-site island is expected in the whole graph (≥ 1;
/// docs/algorithm.md, "Island bound").
double island_scale(const SiteGraph& graph, const std::vector<Gaussian>& gaussians, double beta, double beta2);

}  // namespace mrf
