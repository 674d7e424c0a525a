// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file estimate.hpp
/// Parameter estimation on a given label field (Lavoué & Wolf 2008, §6).

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <mrf/labelling.hpp>
#include <mrf/model.hpp>
#include <mrf/site_graph.hpp>

namespace mrf {

struct GaussianOptions {
  /// Variance floor, as a fraction of the mean per-component variance of all
  /// observations: Σ_l ← Σ_l + ε I with ε = floor × mean_j var(y_j) (ε = floor
  /// when the observations are constant). Keeps one-site and constant clusters
  /// from giving a singular Σ.
  double variance_floor = 1e-3;
};

/// Maximum-likelihood mean and covariance of the observations of each label
/// (covariance normalised by the count, not count − 1), plus the floor.
/// A label with no site gets the global mean and covariance, with a warning.
/// \param observations n by d matrix
/// \param labels       n labels, each < C
/// \param warnings     receives one message per empty label
/// \return C Gaussians
std::vector<Gaussian> estimate_gaussians(const Eigen::MatrixXd& observations, const Labelling& labels, int C,
                                         const GaussianOptions& options, std::vector<std::string>& warnings);

/// How Derin–Elliott groups sites into histograms for eq. (17).
enum class DerinElliottGrouping {
  /// By the full neighbourhood configuration (A_1..A_C, B_1..B_C), as the
  /// paper words it (the reference behaviour).
  configuration,
  /// By the agreement difference (A_l − A_m, B_l − B_m) of the label pair,
  /// which is all that eq. (17) sees: fewer, fuller histograms.
  difference,
};

struct DerinElliottOptions {
  DerinElliottGrouping grouping = DerinElliottGrouping::configuration;
  /// An equation (xs, x's, neighbourhood) is used only when both labellings
  /// occur at least this many times (Derin & Elliott discard low counts).
  std::size_t min_count = 5;
  /// α₁, held fixed as in the paper ("we set one of the parameters α_i to 1").
  double alpha1 = 1.0;
  /// β used when no usable equation constrains it.
  double fallback_beta = 1.0;
  /// On a weighted graph: the quantum of the weighted sums A_l, B_l, as a
  /// fraction of the mean positive clique weight of their kind (> 0); see
  /// estimate_prior. Unused on an unweighted graph. Finer quanta leave fewer
  /// sites per histogram and fewer equations: on a planted field of weights
  /// spread over [0.2, 2.5], 0.05 to 0.25 put α₂ 0.15 to 0.45 off, 0.5 and 1
  /// within 0.05.
  double weight_quantum = 0.5;
};

/// Which estimator produced a PriorEstimate.
enum class PriorMethod {
  /// Least squares on histogram equations (Derin & Elliott 1987, the paper's §6).
  derin_elliott,
  /// Maximum pseudo-likelihood (Besag 1975), estimate_prior_mpl.
  pseudo_likelihood,
};

/// "derin-elliott" or "pseudo-likelihood".
std::string_view to_string(PriorMethod m);

struct PriorEstimate {
  /// C entries; alpha[0] = options.alpha1 (unless the caller fixed every α).
  std::vector<double> alpha;
  double beta = 0.0;
  double beta2 = 0.0;
  /// Histograms seen, and equations kept, in the system that was solved.
  std::size_t groups = 0, equations = 0;
  /// Grouping and threshold of that system (see the relaxation in estimate_prior).
  DerinElliottGrouping grouping = DerinElliottGrouping::configuration;
  std::size_t min_count = 0;
  /// True when the system could not determine (some of) the parameters and
  /// defaults were used; warnings say which.
  bool fallback = false;
  std::vector<std::string> warnings;
  /// The estimator that produced this estimate.
  PriorMethod method = PriorMethod::derin_elliott;
  /// Pseudo-likelihood only: Newton iterations, and ln PL = Σ_s ln P(x_s | x_Ns) at the estimate.
  int iterations = 0;
  double log_pseudo_likelihood = 0.0;
};

/// Least-squares estimate of α and β (Derin & Elliott 1987), eqs. (14)-(18).
///
/// For a site s with label l, the prior energy terms that depend on l are
/// θᵀ N(l, x_Ns) with N = [δ(l,1..C), −2 A_l, −2 B_l], where A_l (B_l) sums,
/// over the neighbours t with x_t = l, the number of 3-site (2-site) cliques
/// containing s and t. Eq. (17) for labels l < m reads
/// θᵀ[N(m) − N(l)] = ln(P(l, x_Ns) / P(m, x_Ns)), and its left side depends on
/// the neighbourhood only through (A_l − A_m, B_l − B_m); so for each label
/// pair the sites labelled l or m are grouped (by their full configuration, or
/// by that difference: DerinElliottGrouping), and a group whose counts n_l,
/// n_m both reach min_count gives one row with right side ln(n_l / n_m).
/// The system is solved by complete orthogonal decomposition (the
/// pseudo-inverse solution). When it leaves a parameter undetermined (rank
/// below the number of unknowns: typical of a median-filtered field, whose
/// configurations are rarely shared by two labels), the estimate is retried
/// with difference grouping, then with min_count = 1; a warning says so. If
/// no attempt determines every parameter, alpha = alpha1 for every label and
/// beta = fallback_beta are returned, with fallback = true and a warning. β (β₂) is estimated only when the graph has
/// 3-site (2-site) cliques, else it is 0.
///
/// On a weighted graph A_l (B_l) sums the clique weights instead of counting
/// cliques, and real sums seldom repeat, so histograms would hold one site
/// each and give no equation. Sites are therefore grouped by the sums
/// quantised to q₃ = weight_quantum · w̄₃ (q₂ likewise), w̄ the mean positive
/// weight of the kind: configuration (round(A_l / q₃), round(B_l / q₂)), or
/// difference (round((A_l − A_m) / q₃), …) of the configurations' mean real
/// sums; a row's coefficients are its group's mean real differences, not the
/// quanta, so only the pooling is approximate. The grouping is
/// that of the integer counts and the estimate exact when the weights are
/// multiples of a step no finer than the quantum (all equal, or 1 and 2 with
/// the default quantum): every weight 2 then gives half the β of weight 1 on
/// the same labels.
/// \param labels n labels, each < C
/// \throws mrf::Error on mismatched sizes, labels out of range or a weight_quantum that is not > 0
PriorEstimate estimate_prior(const SiteGraph& graph, const Labelling& labels, int C,
                             const DerinElliottOptions& options = {});

struct PseudoLikelihoodOptions {
  /// α₁, held fixed (α is identified only up to a common shift), as in Derin–Elliott.
  double alpha1 = 1.0;
  /// When set (C entries), every α is held at these values and only β (β₂) is estimated.
  std::optional<std::vector<double>> alpha;
  /// Ridge ρ: the maximised function is ln PL / n − ½ ρ ‖θ‖² (θ the free parameters).
  /// It keeps the estimate finite on fields that their neighbourhoods predict
  /// perfectly (a smooth MAP labelling, where ln PL grows without bound in β) and
  /// for labels that never occur; on a Gibbs field its bias is O(ρ).
  double ridge = 1e-3;
  /// Newton iterations at most.
  int max_iterations = 100;
  /// Stops when the largest component of the gradient of ln PL / n − ½ ρ ‖θ‖² is below this.
  double tolerance = 1e-9;
};

/// Maximum pseudo-likelihood estimate of α and β (Besag 1975).
///
/// For a site s with label l the local prior energy is
/// U_s(l) = α_l − 2 β A_l − 2 β₂ B_l (A_l, B_l as in estimate_prior: the
/// weighted sums on a weighted graph, used exactly), and the
/// pseudo-likelihood is PL = Π_s P(x_s | x_Ns) with
/// P(l | x_Ns) = exp(−U_s(l)) / Σ_m exp(−U_s(m)). ln PL is concave in
/// θ = (α_2..α_C, β, β₂) (α₁ = alpha1 fixed; or θ = (β, β₂) with options.alpha),
/// so Newton's method with a backtracking line search finds the maximum of
/// ln PL / n − ½ ρ ‖θ‖². Sites with the same label and neighbourhood
/// configuration are pooled, so one Newton step costs O(configurations · C · |θ|²).
/// Unlike Derin–Elliott it needs no configuration seen with two labels, so it
/// also works on the smooth fields of a MAP labelling. A warning is added when
/// the ridge, not the data, bounds β (the field is predicted almost perfectly by
/// its neighbourhoods) or a label never occurs. β (β₂) is estimated only when the
/// graph has 3-site (2-site) cliques, else it is 0.
/// \param labels n labels, each < C
/// 	hrows mrf::Error on mismatched sizes, labels out of range, or options.alpha of the wrong size
PriorEstimate estimate_prior_mpl(const SiteGraph& graph, const Labelling& labels, int C,
                                 const PseudoLikelihoodOptions& options = {});

}  // namespace mrf
