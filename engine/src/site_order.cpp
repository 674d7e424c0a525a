// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/site_order.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <mrf/error.hpp>

namespace mrf {
namespace {

constexpr std::size_t large_graph = std::size_t{1} << 16;
constexpr SiteIndex far_apart = SiteIndex{1} << 15;

// The cliques renamed by rank (rank[old] = new index) with their weights,
// listed by increasing smallest new index (stable: a counting sort).
template <std::size_t K>
void rename_cliques(const std::vector<std::array<SiteIndex, K>>& cliques, std::span<const double> weights,
                    const std::vector<SiteIndex>& rank, std::vector<std::array<SiteIndex, K>>& out,
                    std::vector<double>& out_weights) {
  const std::size_t n = rank.size();
  std::vector<std::uint32_t> start(n + 1, 0);
  auto first = [&](const std::array<SiteIndex, K>& c) {
    SiteIndex m = rank[c[0]];
    for (std::size_t a = 1; a < K; ++a) m = std::min(m, rank[c[a]]);
    return m;
  };
  for (const auto& c : cliques) ++start[first(c) + 1];
  for (std::size_t s = 0; s < n; ++s) start[s + 1] += start[s];
  out.resize(cliques.size());
  if (!weights.empty()) out_weights.resize(cliques.size());
  for (std::size_t i = 0; i < cliques.size(); ++i) {
    const std::uint32_t at = start[first(cliques[i])]++;
    for (std::size_t a = 0; a < K; ++a) out[at][a] = rank[cliques[i][a]];
    if (!weights.empty()) out_weights[at] = weights[i];
  }
}

}  // namespace

bool has_poor_locality(const SiteGraph& graph) {
  const std::size_t n = graph.size();
  if (n < large_graph) return false;
  const std::span<const std::uint32_t> offsets = graph.neighbour_offsets();
  const std::span<const SiteIndex> sites = graph.neighbour_sites();
  std::size_t far = 0;
  for (SiteIndex s = 0; s < n; ++s)
    for (std::uint32_t e = offsets[s]; e < offsets[s + 1]; ++e)
      far += (sites[e] > s ? sites[e] - s : s - sites[e]) > far_apart;
  return 4 * far > sites.size();
}

std::vector<SiteIndex> breadth_first_order(const SiteGraph& graph) {
  const std::size_t n = graph.size();
  std::vector<SiteIndex> order;
  order.reserve(n);
  std::vector<std::uint32_t> mark(n, 0);  // the last search that reached each site, 0: none
  std::uint32_t search = 0;
  // Appends the sites of root's component to order, breadth first (order is
  // the queue); returns the last site reached.
  const auto visit = [&](SiteIndex root) {
    const std::size_t first = order.size();
    mark[root] = ++search;
    order.push_back(root);
    for (std::size_t head = first; head < order.size(); ++head)
      for (const SiteIndex t : graph.neighbours(order[head]))
        if (mark[t] != search) mark[t] = search, order.push_back(t);
    return order.back();
  };
  for (SiteIndex root = 0; root < n; ++root) {
    if (mark[root] != 0) continue;
    const std::size_t first = order.size();
    const SiteIndex far = visit(root);
    order.resize(first);
    visit(far);
  }
  return order;
}

SiteGraph permute_sites(const SiteGraph& graph, std::span<const SiteIndex> order, int threads) {
  const std::size_t n = graph.size();
  if (order.size() != n)
    throw Error("site order: " + std::to_string(order.size()) + " entries for " + std::to_string(n) + " sites");
  constexpr SiteIndex unset = ~SiteIndex{0};
  std::vector<SiteIndex> rank(n, unset);
  for (std::size_t i = 0; i < n; ++i) {
    if (order[i] >= n || rank[order[i]] != unset)
      throw Error("site order: entry " + std::to_string(i) + " (" + std::to_string(order[i]) +
                  ") is not a site or repeats one; the order must be a permutation of the sites");
    rank[order[i]] = static_cast<SiteIndex>(i);
  }
  std::vector<Pair> pairs;
  std::vector<Triple> triples;
  std::vector<double> pair_weights, triple_weights;
  const bool weighted = graph.weighted();
  rename_cliques(graph.pairs(), weighted ? graph.pair_weights() : std::span<const double>{}, rank, pairs,
                 pair_weights);
  rename_cliques(graph.triples(), weighted ? graph.triple_weights() : std::span<const double>{}, rank, triples,
                 triple_weights);
  return SiteGraph(n, std::move(pairs), std::move(pair_weights), std::move(triples), std::move(triple_weights),
                   threads);
}

}  // namespace mrf
