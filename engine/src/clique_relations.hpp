// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The per-relation clique multiplicities the Potts prior reads, weighted or not.
// Internal: not part of the library's interface.

#include <cstdint>
#include <type_traits>

#include <mrf/site_graph.hpp>

namespace mrf::detail {

/// Calls f(relations) with the multiplicities of every neighbour relation in
/// the layout of SiteGraph::neighbour_cliques(): the weighted sums
/// (const NeighbourWeights*) on a weighted graph, else the integer counts
/// (const NeighbourCliques*). Both have members triples and pairs, so one
/// generic kernel serves both, and an unweighted graph keeps its exact
/// integer arithmetic and its 4 bytes per relation.
template <class F>
decltype(auto) with_relations(const SiteGraph& g, F&& f) {
  if (g.weighted()) return f(g.neighbour_weights().data());
  return f(g.neighbour_cliques().data());
}

/// The type that sums multiplicities of relations R exactly: integers for
/// counts, double for weights.
template <class R>
using RelationSum = std::conditional_t<std::is_same_v<std::remove_cvref_t<R>, NeighbourWeights>, double, long long>;

}  // namespace mrf::detail
