// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The neighbourhood configuration of a site, shared by the prior estimators.
// Internal: not part of the library's interface.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <mrf/labelling.hpp>
#include <mrf/site_graph.hpp>

#include "clique_relations.hpp"

namespace mrf::detail {

/// Writes A_0..A_{C−1}, then B_0..B_{C−1}, of site s to out[0, 2C): A_t (B_t)
/// sums, over the neighbours u of s with labels[u] = t, the number of 3-site
/// (2-site) cliques that hold s and u.
inline void neighbourhood_counts(const SiteGraph& graph, const Labelling& labels, int C, SiteIndex s,
                                 std::int32_t* out) {
  const std::span<const SiteIndex> neighbours = graph.neighbours(s);
  const std::span<const NeighbourCliques> cliques = graph.cliques_with(s);
  std::fill(out, out + 2 * C, 0);
  for (std::size_t k = 0; k < neighbours.size(); ++k) {
    const Label t = labels[neighbours[k]];
    out[t] += cliques[k].triples;
    out[C + t] += cliques[k].pairs;
  }
}

/// The same sums on any graph: weighted sums on a weighted graph
/// (clique_relations.hpp), the counts otherwise, as doubles.
inline void neighbourhood_sums(const SiteGraph& graph, const Labelling& labels, int C, SiteIndex s, double* out) {
  const std::span<const SiteIndex> neighbours = graph.neighbours(s);
  std::fill(out, out + 2 * C, 0.0);
  with_relations(graph, [&](const auto* relations) {
    const auto* cliques = relations + graph.neighbour_offsets()[s];
    for (std::size_t k = 0; k < neighbours.size(); ++k) {
      const Label t = labels[neighbours[k]];
      out[t] += cliques[k].triples;
      out[C + t] += cliques[k].pairs;
    }
  });
}

/// FNV-1a over the entries: a hash for configurations as map keys.
struct ConfigurationHash {
  std::size_t operator()(const std::vector<std::int32_t>& v) const {
    std::uint64_t h = 1469598103934665603ULL;
    for (std::int32_t x : v) h = (h ^ static_cast<std::uint32_t>(x)) * 1099511628211ULL;
    return static_cast<std::size_t>(h);
  }
  std::size_t operator()(const std::vector<double>& v) const {
    std::uint64_t h = 1469598103934665603ULL;
    for (double x : v) h = (h ^ std::bit_cast<std::uint64_t>(x)) * 1099511628211ULL;
    return static_cast<std::size_t>(h);
  }
};

}  // namespace mrf::detail
