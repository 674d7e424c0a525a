// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/trws.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <mrf/error.hpp>

#include "clique_relations.hpp"

namespace mrf {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

// The relations of non-zero weight, each once (an edge), and every site's
// edges in increasing order of the other site, lower neighbours first.
struct Chains {
  std::vector<double> weight;          // w_st of each edge
  std::vector<std::uint32_t> offsets;  // n + 1 into site, edge
  std::vector<SiteIndex> site;         // the other site of each entry
  std::vector<std::uint32_t> edge;     // its edge
  std::vector<std::uint32_t> lower;    // entries of each row whose site is lower
};

Chains chains_of(const Energy& energy) {
  const SiteGraph& g = energy.graph();
  const std::size_t n = g.size();
  const auto offsets = g.neighbour_offsets();
  const auto neighbours = g.neighbour_sites();
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  // The edge of every entry of the neighbour rows, or none. The weight is read
  // once, from the lower site's row, so that both ends agree on it exactly.
  std::vector<std::uint32_t> entry_edge(neighbours.size(), none);
  std::vector<std::uint32_t> lower_seen(n, 0);
  Chains c;
  detail::with_relations(g, [&](const auto* relations) {
    for (SiteIndex s = 0; s < n; ++s) {
      for (std::uint32_t k = offsets[s]; k < offsets[s + 1]; ++k) {
        const SiteIndex t = neighbours[k];
        if (t < s) continue;
        // Rows are sorted and the graph symmetric: the lower neighbours of t
        // reach it in increasing order, its row's order.
        const std::uint32_t r = offsets[t] + lower_seen[t]++;
        const double w = 2.0 * (energy.beta() * static_cast<double>(relations[k].triples) +
                                energy.beta2() * static_cast<double>(relations[k].pairs));
        if (w == 0.0) continue;
        if (c.weight.size() >= none) throw Error("graph too large for trws");
        entry_edge[k] = entry_edge[r] = static_cast<std::uint32_t>(c.weight.size());
        c.weight.push_back(w);
      }
    }
  });
  c.offsets.assign(n + 1, 0);
  c.lower.assign(n, 0);
  for (SiteIndex s = 0; s < n; ++s) {
    for (std::uint32_t k = offsets[s]; k < offsets[s + 1]; ++k) {
      if (entry_edge[k] == none) continue;
      c.site.push_back(neighbours[k]);
      c.edge.push_back(entry_edge[k]);
      c.lower[s] += neighbours[k] < s;
    }
    c.offsets[s + 1] = static_cast<std::uint32_t>(c.site.size());
  }
  return c;
}

// The Potts message M(b) = min(h(b) − w, min_{a≠b} h(a)) into out, shifted to
// a minimum of 0; returns the shift.
double potts_message(const double* h, double w, int C, double* out) {
  double first = infinity, second = infinity;
  int arg = 0;
  for (int l = 0; l < C; ++l) {
    if (h[l] < first) {
      second = first, first = h[l], arg = l;
    } else if (h[l] < second) {
      second = h[l];
    }
  }
  double shift = infinity;
  for (int b = 0; b < C; ++b) {
    out[b] = std::min(h[b] - w, b == arg ? second : first);
    shift = std::min(shift, out[b]);
  }
  for (int b = 0; b < C; ++b) out[b] -= shift;
  return shift;
}

// Each site its lowest unary label: the minimum when there is no pair term.
Labelling unary_minimum(const Energy& energy) {
  const int C = energy.labels();
  Labelling x(energy.graph().size(), 0);
  for (SiteIndex s = 0; s < x.size(); ++s) {
    const double* u = energy.unary_row(s);
    x[s] = static_cast<Label>(std::min_element(u, u + C) - u);
  }
  return x;
}

}  // namespace

TrwsResult trws(const Energy& energy, const TrwsOptions& o) {
  if (o.max_iterations < 0) throw Error("trws iterations must be >= 0");
  if (!(o.tolerance >= 0.0) || !(o.stall_tolerance >= 0.0)) throw Error("trws tolerances must be >= 0");
  if (o.stall_iterations < 1) throw Error("trws stall iterations must be >= 1");
  const std::size_t n = energy.graph().size();
  const int C = energy.labels();
  const Chains chains = chains_of(energy);
  TrwsResult result;
  if (C == 1 || chains.weight.empty()) {
    // One labelling, or independent sites: the exact minimum, which is its own bound.
    result.labels = unary_minimum(energy);
    result.energy = energy.total(result.labels);
    result.lower_bound = result.energy;
    return result;
  }

  const std::size_t Cz = static_cast<std::size_t>(C);
  std::vector<double> message(chains.weight.size() * Cz, 0.0);
  std::vector<double> a(Cz), d(Cz), h(Cz);
  Labelling x(n, 0), previous(n, 0);
  double best_energy = infinity;
  std::vector<double> best_bounds;  // the highest bound after each iteration
  double best_bound = -infinity;
  auto chain_count = [&](SiteIndex s) {
    const std::uint32_t degree = chains.offsets[s + 1] - chains.offsets[s], lower = chains.lower[s];
    return std::max<std::uint32_t>({lower, degree - lower, 1});
  };

  for (int iteration = 1; iteration <= o.max_iterations; ++iteration) {
    // Forward pass: messages to higher neighbours, and the labels.
    long double forward_bound = 0.0L;
    for (SiteIndex s = 0; s < n; ++s) {
      const std::uint32_t begin = chains.offsets[s], split = begin + chains.lower[s], end = chains.offsets[s + 1];
      const double* u = energy.unary_row(s);
      std::copy(u, u + C, a.begin());
      for (std::uint32_t k = split; k < end; ++k) {
        const double* m = message.data() + chains.edge[k] * Cz;  // M_{t→s}, t > s: of the last backward pass
        for (std::size_t l = 0; l < Cz; ++l) a[l] += m[l];
      }
      d = a;
      for (std::uint32_t k = begin; k < split; ++k) {
        const double* m = message.data() + chains.edge[k] * Cz;  // M_{t→s}, t < s: of this pass
        for (std::size_t l = 0; l < Cz; ++l) d[l] += m[l];
      }
      // The label, given those of the lower neighbours: the true pair terms for them.
      for (std::uint32_t k = begin; k < split; ++k) a[x[chains.site[k]]] -= chains.weight[chains.edge[k]];
      x[s] = static_cast<Label>(std::min_element(a.begin(), a.end()) - a.begin());

      const std::uint32_t n_s = chain_count(s), higher = end - split;
      const double gamma = 1.0 / n_s;
      forward_bound += static_cast<long double>(n_s - higher) / n_s * *std::min_element(d.begin(), d.end());
      for (std::uint32_t k = split; k < end; ++k) {
        double* m = message.data() + chains.edge[k] * Cz;
        for (std::size_t l = 0; l < Cz; ++l) h[l] = gamma * d[l] - m[l];
        forward_bound += potts_message(h.data(), chains.weight[chains.edge[k]], C, m);  // now M_{s→t}
      }
    }
    // Backward pass: messages to lower neighbours.
    long double backward_bound = 0.0L;
    for (SiteIndex s = static_cast<SiteIndex>(n); s-- > 0;) {
      const std::uint32_t begin = chains.offsets[s], split = begin + chains.lower[s], end = chains.offsets[s + 1];
      const double* u = energy.unary_row(s);
      std::copy(u, u + C, d.begin());
      for (std::uint32_t k = begin; k < end; ++k) {
        const double* m = message.data() + chains.edge[k] * Cz;
        for (std::size_t l = 0; l < Cz; ++l) d[l] += m[l];
      }
      const std::uint32_t n_s = chain_count(s), lower = split - begin;
      const double gamma = 1.0 / n_s;
      backward_bound += static_cast<long double>(n_s - lower) / n_s * *std::min_element(d.begin(), d.end());
      for (std::uint32_t k = begin; k < split; ++k) {
        double* m = message.data() + chains.edge[k] * Cz;
        for (std::size_t l = 0; l < Cz; ++l) h[l] = gamma * d[l] - m[l];
        backward_bound += potts_message(h.data(), chains.weight[chains.edge[k]], C, m);
      }
    }

    const double e = energy.total(x);
    const double bound = static_cast<double>(std::max(forward_bound, backward_bound));
    std::size_t changes = 0;
    for (std::size_t s = 0; s < n; ++s) changes += x[s] != previous[s];
    previous = x;
    if (e < best_energy) best_energy = e, result.labels = x;
    best_bound = std::max(best_bound, bound);
    best_bounds.push_back(best_bound);
    result.energy_trace.push_back(e);
    result.bound_trace.push_back(bound);
    result.iterations = iteration;
    if (o.on_sweep && !o.on_sweep(SweepInfo{iteration, o.max_iterations, 0.0, e, changes, &x})) {
      result.stopped = true;
      break;
    }
    const double upper = std::min(best_energy, o.upper_bound.value_or(infinity));
    const double scale = std::max(std::abs(upper), static_cast<double>(n));
    if (upper - best_bound <= o.tolerance * scale) break;
    if (iteration > o.stall_iterations &&
        best_bound - best_bounds[static_cast<std::size_t>(iteration - 1 - o.stall_iterations)] <=
            o.stall_tolerance * scale)
      break;
  }
  if (result.labels.empty()) result.labels = unary_minimum(energy);  // no iteration ran
  result.energy = energy.total(result.labels);
  result.lower_bound = result.iterations > 0 ? best_bound : -infinity;
  return result;
}

}  // namespace mrf
