// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file trws.hpp
/// Sequential tree-reweighted message passing (TRW-S, Kolmogorov 2006): a
/// labelling and a lower bound on the minimum of U, for any C and any sign of β.
///
/// The prior of eqs. (6)-(8) is a pairwise Potts model (see Energy):
///
///   U(x) = Σ_s θ_s(x_s) + Σ_{s<t} θ_st(x_s, x_t),   θ_s(l) = α_l + E_obs(y_s | l),
///   θ_st(a, b) = −w_st δ(a, b),   w_st = 2 (β T_st + β₂ P_st),
///
/// T_st, P_st the (weighted) numbers of 3- and 2-site cliques containing s and t.
/// TRW-S maximises the bound of the LP relaxation of this energy over its
/// reparametrisations (messages M_{s→t}, C values per relation), decomposed into
/// monotonic chains of increasing position in a fixed order of the sites: a
/// breadth-first order, each connected component from a site far from its
/// lowest-index one, so that neighbours get near positions and the chains run
/// along the surface (on the demo meshes this about halves the iterations a
/// certificate takes against the sites' own order, and on a path one chain
/// covers every relation). "Lower" and "higher" below refer to positions: site
/// s lies on n_s = max(#lower neighbours, #higher neighbours, 1) chains and
/// takes the share γ_s = 1/n_s of its reparametrised unary term on each. One
/// iteration is a forward pass over the sites in order, sending messages to the
/// higher neighbours, and a backward pass in the reverse order, sending them to
/// the lower ones. A Potts message costs O(C):
///
///   M_{s→t}(b) = min( h(b) − w_st, min_{a≠b} h(a) ),   h = γ_s θ̄_s − M_{t→s},
///
/// θ̄_s the unary term plus every message into s; messages are shifted to a
/// minimum of 0. After each pass, the chains' minima, found by the dynamic
/// programme that the pass just completed, sum to a lower bound on min U:
///
///   Φ = Σ_{relations} c_{s→t} + Σ_s (1 − k_s / n_s) min_l θ̄_s(l),
///
/// c_{s→t} the shift of the pass's message s→t and k_s the number of neighbours
/// s sent to (the higher ones in the forward pass, the lower ones in the
/// backward pass). Labels are decoded in each forward pass as TRW-S does: site s
/// takes argmin_l θ_s(l) + Σ_{t lower} θ_st(x_t, l) + Σ_{t higher} M_{t→s}(l),
/// its lower neighbours being labelled already (ties: the lower label). Relations of
/// weight w_st = 0 are no part of the model and of no chain.
///
/// Reference: V. Kolmogorov, Convergent tree-reweighted message passing for
/// energy minimization. IEEE PAMI 28(10), 2006.

#include <optional>
#include <vector>

#include <mrf/energy.hpp>
#include <mrf/optimize_result.hpp>

namespace mrf {

struct TrwsOptions {
  /// Iterations (one forward and one backward pass each) at most.
  int max_iterations = 200;
  /// Stops once the energy to certify (upper_bound if set, else the lowest
  /// energy found) is within tolerance × max(|U|, n) of the bound: a relative
  /// gap, or where |U| < n a gap per site, below tolerance.
  double tolerance = 1e-4;
  /// Stops once the last stall_iterations iterations raised the bound by at
  /// most stall_fraction of the gap left: the bound has converged to the LP
  /// relaxation's, or creeps so slowly that the gap would not close in 50 times
  /// as many iterations.
  double stall_fraction = 0.02;
  int stall_iterations = 10;
  /// The energy of a labelling known beforehand (the one to certify), or unset.
  /// When set, only it counts for the tolerance: a lower labelling found on the
  /// way does not stop the run, since the bound certifies the given one.
  std::optional<double> upper_bound;
  /// Called after every iteration (sweep = iteration, energy = U of its decoded
  /// labels, summed over the pair terms as they are decoded: U up to rounding).
  SweepCallback on_sweep;
};

struct TrwsResult {
  /// n labels: the decoded labelling of lowest energy over the iterations.
  Labelling labels;
  /// U(labels), recomputed from scratch.
  double energy = 0.0;
  /// The highest bound of any pass: lower_bound ≤ min U ≤ energy (up to
  /// rounding); −∞ when max_iterations = 0.
  double lower_bound = 0.0;
  /// Iterations done.
  int iterations = 0;
  /// Per iteration: U of its decoded labelling (as on_sweep sees it), and its
  /// bound (the higher of its two passes').
  std::vector<double> energy_trace, bound_trace;
  /// True if the callback stopped the run.
  bool stopped = false;
};

/// TRW-S from zero messages (no start labelling), sequential; deterministic.
/// C = 1 and graphs without relations are solved exactly at once (0 iterations).
/// \throws mrf::Error on options out of range (max_iterations < 0, a negative tolerance)
TrwsResult trws(const Energy& energy, const TrwsOptions& options = {});

}  // namespace mrf
