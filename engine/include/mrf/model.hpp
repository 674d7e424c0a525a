// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file model.hpp
/// Parameters of the MRF of Lavoué & Wolf 2008: multi-level logistic prior,
/// eqs. (6)-(8), and a Gaussian observation model per label, eq. (9).

#include <array>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <mrf/enum_names.hpp>

namespace mrf {

/// Which per-site observation energy E_obs(y | l) the posterior uses.
enum class ObservationEnergy {
  /// Negative log-likelihood: ½ (y−μ)ᵀ Σ⁻¹ (y−μ) + ½ ln det(2πΣ). Default: makes
  /// U the negative log posterior, so labels of unequal spread compare fairly.
  nll,
  /// Eq. (12) of the paper as printed: (y−μ)ᵀ Σ⁻¹ (y−μ).
  paper,
};

/// The names of the observation energies, with a phrase of help each.
inline constexpr std::array<EnumName<ObservationEnergy>, 2> observation_energy_names{{
    {ObservationEnergy::nll, "nll", "Gaussian negative log-likelihood"},
    {ObservationEnergy::paper, "paper", "eq. 12 as printed"},
}};

/// "nll" or "paper".
constexpr std::string_view to_string(ObservationEnergy e) { return enum_name(observation_energy_names, e); }
/// Parses "nll" or "paper"; throws mrf::Error otherwise.
inline ObservationEnergy parse_observation_energy(std::string_view name) {
  return parse_enum(observation_energy_names, name, "observation energy");
}

/// Gaussian of one label: d-vector mean and d by d covariance (symmetric
/// positive definite once the variance floor is applied).
struct Gaussian {
  Eigen::VectorXd mean;
  Eigen::MatrixXd covariance;
};

/// The full model. With C = alpha.size() labels, the posterior energy is
///
///   U(x) = Σ_s [α_{x_s} + E_obs(y_s | x_s)] + β Σ_{3-cliques c} w_c γ(c) + β₂ Σ_{2-cliques c} w_c γ(c),
///   γ(c) = −Σ_{(s,s') ∈ c×c, s≠s'} δ(x_s, x_s'),
///
/// so a triangle with three equal labels has γ = −6 and an equal pair γ = −2.
/// The clique weights w_c ≥ 0 belong to the SiteGraph (1 unless it was built
/// with weights): β and β₂ scale every clique of their size, w_c each one.
struct Model {
  /// α_l, C entries: the label's prior cost (lower = more frequent).
  std::vector<double> alpha;
  /// β: weight of the 3-site (triangle) cliques; > 0 favours equal labels.
  double beta = 0.0;
  /// β₂: weight of the 2-site cliques (graphs without triangles).
  double beta2 = 0.0;
  /// One Gaussian per label (C entries), or empty for a prior-only model.
  std::vector<Gaussian> gaussians;
  /// Observation energy convention.
  ObservationEnergy observation = ObservationEnergy::nll;

  /// Number of labels C.
  int labels() const { return static_cast<int>(alpha.size()); }
};

}  // namespace mrf
