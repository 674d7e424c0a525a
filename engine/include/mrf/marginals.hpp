// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file marginals.hpp
/// Posterior marginals of the model by Gibbs sampling at temperature 1, the
/// labelling that maximises them (MPM) and the confidence of a labelling.

#include <cstdint>
#include <vector>

#include <mrf/energy.hpp>
#include <mrf/labelling.hpp>
#include <mrf/optimize_result.hpp>

namespace mrf {

struct MarginalOptions {
  /// Sweeps run before any is counted. The chain starts from the labelling
  /// given (the MAP labelling in the pipeline), already in the bulk of the
  /// posterior, so few are needed.
  int burn_in = 20;
  /// Sweeps counted after the burn-in (at least 1).
  int samples = 200;
  /// Same seed, same marginals; the draw for a site depends on (seed, sweep, site) only.
  std::uint64_t seed = 0;
  /// Worker threads; 0 = all cores. The marginals do not depend on it.
  int threads = 1;
  /// Called after every sweep, burn-in and counted ones alike (SweepInfo::sweeps
  /// = burn_in + samples, temperature 1); return false to stop early.
  SweepCallback on_sweep;
};

/// The posterior marginals P(x_s = l | y), n by C.
struct Marginals {
  /// C.
  int labels = 0;
  /// n·C values, row-major: p[s·C + l] = P(x_s = l | y); each row sums to 1.
  std::vector<double> p;
  /// Sweeps run, and how many of them were counted (fewer than asked if the callback stopped the run).
  int sweeps = 0, samples = 0;
  bool stopped = false;

  std::size_t sites() const { return labels > 0 ? p.size() / static_cast<std::size_t>(labels) : 0; }
  double at(SiteIndex s, Label l) const { return p[static_cast<std::size_t>(s) * labels + l]; }
};

/// Estimates the posterior marginals of P(x | y) ∝ exp(−U(x)) (energy.hpp) by
/// Gibbs sampling at temperature 1:
///
///   P(x_s = l | y) ≈ (1/S) Σ_{k=1..S} P(x_s = l | x^(k)_{N(s)}, y),
///   P(x_s = l | x_{N(s)}, y) = e^{−U_s(l)} / Σ_m e^{−U_s(m)},
///
/// U_s(l) the part of U that depends on x_s (Energy::local), x^(k)_{N(s)} the
/// labels of the neighbours of s when s is drawn in counted sweep k. The
/// sweeps are those of anneal with heat-bath updates at constant T = 1 (the
/// same colour classes, counter-based random numbers and threads), so the
/// marginals are identical for every thread count. Each update's conditional
/// distribution, which the heat bath computes to draw the label, is averaged
/// instead of the drawn label's indicator: both have the posterior marginal as
/// their expectation (every state of a Gibbs scan in equilibrium is a draw of
/// the posterior), and the conditional's variance is the smaller (Rao–Blackwell),
/// so a site whose neighbours leave it nearly certain gets a value near 1 rather
/// than a count of rare flips.
///
/// Why: the labelling that minimises the expected number of wrongly labelled
/// sites under the posterior, E[Σ_s [x̂_s ≠ x_s] | y] = Σ_s (1 − P(x_s = x̂_s | y)),
/// takes at each site the label of largest marginal (the maximiser of the
/// posterior marginals, MPM; mpm_labels), whereas the MAP labelling minimises
/// the probability of any site being wrong. The marginal of the label a
/// labelling gives a site is that site's confidence (label_confidence).
///
/// \param energy the bound model (n sites, C labels)
/// \param start  n labels, each < C: the chain's first state
/// \throws mrf::Error on bad options or labels
Marginals estimate_marginals(const Energy& energy, Labelling start, const MarginalOptions& options = {});

/// For each site, the label of largest marginal (ties: the smallest label).
Labelling mpm_labels(const Marginals& marginals);

/// For each site s, P(x_s = labels[s] | y): the confidence of the labelling, in [0, 1].
/// \throws mrf::Error unless labels has one entry per site of marginals, each < C
std::vector<double> label_confidence(const Marginals& marginals, const Labelling& labels);

}  // namespace mrf
