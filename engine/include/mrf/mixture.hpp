// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file mixture.hpp
/// Gaussian-mixture EM on the observations alone (no spatial term): the
/// observation model and label weights of the `em` estimation strategy.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <mrf/estimate.hpp>
#include <mrf/labelling.hpp>
#include <mrf/model.hpp>

namespace mrf {

struct MixtureOptions {
  /// EM iterations (E-step + M-step) at most.
  int max_iterations = 200;
  /// Stops when the log-likelihood gains less than tolerance · n in one iteration.
  double tolerance = 1e-7;
  /// Seed of the k-means initialisation (fit_mixture only).
  std::uint64_t seed = 0;
  /// Variance floor ε (as estimate_gaussians): after each M-step the eigenvalues
  /// of every covariance are raised to at least ε. The initial Gaussians get + ε I.
  GaussianOptions gaussian;
};

struct MixtureResult {
  /// C components, in the label order of kmeans (increasing mean of the first
  /// attribute component, then the next ones).
  std::vector<Gaussian> gaussians;
  /// C mixture weights w_l, each > 0, summing to 1.
  std::vector<double> weights;
  /// n labels: the component of largest posterior probability of each site.
  Labelling labels;
  /// Σ_s ln Σ_l w_l N(y_s; μ_l, Σ_l) at the returned parameters.
  double log_likelihood = 0.0;
  /// EM iterations made.
  int iterations = 0;
  /// Whether the tolerance was reached before max_iterations.
  bool converged = false;
  /// Vanished components and other things a caller should know.
  std::vector<std::string> warnings;
};

/// Maximum-likelihood fit of a C-component Gaussian mixture by EM (Dempster,
/// Laird & Rubin 1977), started from the Gaussians and proportions of
/// `initial` labels.
///
/// E-step: r_sl = w_l N(y_s; μ_l, Σ_l) / Σ_m w_m N(y_s; μ_m, Σ_m).
/// M-step: w_l = Σ_s r_sl / n, μ_l = Σ_s r_sl y_s / Σ_s r_sl,
/// Σ_l = Σ_s r_sl (y_s − μ_l)(y_s − μ_l)ᵀ / Σ_s r_sl with eigenvalues floored at ε
/// (ε as GaussianOptions), so a collapsing component cannot make the likelihood infinite.
/// A weight that falls below 1 / (2n) is held there (with a warning), so that
/// α = −ln w stays finite. Deterministic: no random draw after the initial labels.
/// \param observations n by d matrix, finite, n ≥ 1
/// \param initial      n labels, each < C (e.g. k-means labels)
/// \throws mrf::Error on mismatched sizes or C out of range
MixtureResult fit_mixture(const Eigen::MatrixXd& observations, const Labelling& initial, int C,
                          const MixtureOptions& options = {});

/// fit_mixture started from kmeans(observations, C, {100, options.seed}).
/// \throws mrf::Error as kmeans (C larger than the number of distinct rows)
MixtureResult fit_mixture(const Eigen::MatrixXd& observations, int C, const MixtureOptions& options = {});

/// ln N(y_s; μ_l, Σ_l) for every site s and component l: an n by C matrix.
/// \param observations n by d matrix
/// \param gaussians    C Gaussians of dimension d, positive definite covariances
/// \throws mrf::Error on a covariance that is not positive definite
Eigen::MatrixXd gaussian_log_densities(const Eigen::MatrixXd& observations, const std::vector<Gaussian>& gaussians);

}  // namespace mrf
