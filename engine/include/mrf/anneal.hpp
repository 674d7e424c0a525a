// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file anneal.hpp
/// Simulated annealing for the MAP labelling (Lavoué & Wolf 2008, §5, §7).

#include <cstdint>

#include <mrf/energy.hpp>
#include <mrf/labelling.hpp>
#include <mrf/optimize_result.hpp>

namespace mrf {

/// How a site's new label is drawn.
enum class SiteUpdate {
  /// Metropolis (the paper): propose a uniformly random different label l and
  /// accept with probability min(1, exp(−Δ/T)).
  metropolis,
  /// Heat bath (Gibbs sampler): draw l with probability ∝ exp(−U_s(l)/T).
  heat_bath,
};

struct AnnealOptions {
  /// T(1), the start temperature (paper: 4).
  double t1 = 4.0;
  /// K in T(i) = T(1)·K^(i−1) (paper: 0.97). K = 1 samples at constant T.
  double cooling = 0.97;
  /// Number of sweeps i_max (paper: 50).
  int iterations = 50;
  /// Same seed, same result; the draw for a site depends on (seed, sweep, site) only.
  std::uint64_t seed = 0;
  SiteUpdate update = SiteUpdate::metropolis;
  /// Worker threads for the sweeps; 0 = all cores. The result does not depend
  /// on it (see anneal).
  int threads = 1;
  /// Optional progress callback.
  SweepCallback on_sweep;
};

/// Anneals from `labels`.
///
/// Each sweep visits the colour classes of a greedy colouring of the neighbour
/// graph (Boost.Graph sequential_vertex_coloring: sites sharing a clique get
/// different colours) one after the other (SiteGraph::colour_classes()).
/// Sites of one class do not interact, so a class is updated in parallel, and
/// the order within a class does not change the result; with the
/// counter-based random numbers (seed, sweep, site) and per-block energy sums
/// added in block order, labels and trace are identical for any thread count.
/// Metropolis runs on graphs of 3-site cliques only (triangle meshes) whose
/// per-site clique counts fit C fields of min(16, ⌊64/C⌋) bits hold, for the
/// call, a word of per-label neighbour counts, the colour position and the
/// unary row of every site (12 + 8·C bytes per site), kept up to date as labels
/// change so that an update reads no neighbour's label; the results are those
/// of the generic sweep.
/// \param energy the bound model (n sites, C labels)
/// \param labels n initial labels, each < C
/// \throws mrf::Error on bad options or labels
OptimizeResult anneal(const Energy& energy, Labelling labels, const AnnealOptions& options = {});

}  // namespace mrf
