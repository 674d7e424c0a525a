// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/trws.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <limits>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/site_order.hpp>

#include "clique_relations.hpp"

namespace mrf {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

// The sites in the order of the chains, and the relations of non-zero weight,
// each once (an edge). Everything is in position space: position p holds site
// site_of[p], and every position's edges are in increasing order of the other
// position, lower neighbours first.
struct Chains {
  std::vector<SiteIndex> site_of;      // n: the site at each position
  std::vector<double> weight;          // w_st of each edge
  std::vector<std::uint32_t> offsets;  // n + 1 into site, edge
  std::vector<SiteIndex> site;         // the other position of each entry
  std::vector<std::uint32_t> edge;     // its edge
  std::vector<std::uint32_t> lower;    // entries of each row whose position is lower
};

Chains chains_of(const Energy& energy) {
  const SiteGraph& g = energy.graph();
  const std::size_t n = g.size();
  const auto offsets = g.neighbour_offsets();
  const auto neighbours = g.neighbour_sites();
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  Chains c;
  // Chains along a breadth-first order: neighbouring sites get near
  // positions, so the monotonic chains run along the surface, and on a path
  // one chain covers every relation.
  c.site_of = breadth_first_order(g);
  std::vector<SiteIndex> position(n);
  for (SiteIndex p = 0; p < n; ++p) position[c.site_of[p]] = p;
  // The edge of every entry of the neighbour rows, or none. The weight is read
  // once, from the row of the site at the lower position, so that both ends
  // agree on it exactly.
  std::vector<std::uint32_t> entry_edge(neighbours.size(), none);
  detail::with_relations(g, [&](const auto* relations) {
    for (SiteIndex p = 0; p < n; ++p) {
      const SiteIndex s = c.site_of[p];
      for (std::uint32_t k = offsets[s]; k < offsets[s + 1]; ++k) {
        const SiteIndex t = neighbours[k];
        if (position[t] < p) continue;
        const double w = 2.0 * (energy.beta() * static_cast<double>(relations[k].triples) +
                                energy.beta2() * static_cast<double>(relations[k].pairs));
        if (w == 0.0) continue;
        if (c.weight.size() >= none) throw Error("graph too large for trws");
        // The entry of s in t's row (rows are sorted, the graph symmetric).
        const std::uint32_t r = static_cast<std::uint32_t>(
            std::lower_bound(neighbours.begin() + offsets[t], neighbours.begin() + offsets[t + 1], s) -
            neighbours.begin());
        entry_edge[k] = entry_edge[r] = static_cast<std::uint32_t>(c.weight.size());
        c.weight.push_back(w);
      }
    }
  });
  c.offsets.assign(n + 1, 0);
  c.lower.assign(n, 0);
  std::vector<std::pair<SiteIndex, std::uint32_t>> row;
  for (SiteIndex p = 0; p < n; ++p) {
    const SiteIndex s = c.site_of[p];
    row.clear();
    for (std::uint32_t k = offsets[s]; k < offsets[s + 1]; ++k)
      if (entry_edge[k] != none) row.emplace_back(position[neighbours[k]], entry_edge[k]);
    std::sort(row.begin(), row.end());
    for (const auto& [q, e] : row) {
      c.site.push_back(q);
      c.edge.push_back(e);
      c.lower[p] += q < p;
    }
    c.offsets[p + 1] = static_cast<std::uint32_t>(c.site.size());
  }
  return c;
}

// The Potts message M(b) = min(h(b) − w, min_{a≠b} h(a)) into out, shifted to
// a minimum of 0; returns the shift. K = C when fixed at compile time, else 0.
template <int K>
double potts_message(const double* h, double w, int C, double* out) {
  if constexpr (K > 0) C = K;
  double first = infinity, second = infinity;
  int arg = 0;
  for (int l = 0; l < C; ++l) {  // selects, not branches: the order of h is unpredictable
    const double v = h[l];
    const bool lower = v < first;
    second = lower ? first : std::min(second, v);
    arg = lower ? l : arg;
    first = lower ? v : first;
  }
  // With w ≥ 0 the minimum is first − w, at arg; with w < 0 it is first, at
  // every b ≠ arg (h(arg) − w > first, second ≥ first).
  const double shift = w >= 0.0 || C == 1 ? first - w : first;
  for (int b = 0; b < C; ++b) out[b] = std::min(h[b] - w, b == arg ? second : first) - shift;
  return shift;
}

// The chain counts n_s = max(#lower, #higher, 1) and their inverses.
struct Shares {
  std::vector<std::uint32_t> chains;
  std::vector<double> gamma;
};

Shares shares_of(const Chains& c) {
  const std::size_t n = c.lower.size();
  Shares sh{std::vector<std::uint32_t>(n), std::vector<double>(n)};
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t degree = c.offsets[s + 1] - c.offsets[s], lower = c.lower[s];
    sh.chains[s] = std::max<std::uint32_t>({lower, degree - lower, 1});
    sh.gamma[s] = 1.0 / sh.chains[s];
  }
  return sh;
}

struct Pass {
  long double forward_bound = 0.0L, backward_bound = 0.0L;
  long double energy = 0.0L;  // U of the labels decoded in the forward pass, from its pair terms
};

// One iteration over the positions s (sites c.site_of[s]): the forward pass
// (messages to higher neighbours and the labels x, by position) and the backward pass (messages to lower neighbours). K = C when
// fixed at compile time (the loops over labels unrolled), else 0.
template <int K>
Pass iterate(const Energy& energy, const Chains& c, const Shares& sh, std::vector<double>& message, Labelling& x) {
  const int C = K > 0 ? K : energy.labels();
  const std::size_t Cz = static_cast<std::size_t>(C), n = x.size();
  double a[max_labels], d[max_labels], h[max_labels];
  Pass p;
  for (SiteIndex s = 0; s < n; ++s) {
    const std::uint32_t begin = c.offsets[s], split = begin + c.lower[s], end = c.offsets[s + 1];
    const double* u = energy.unary_row(c.site_of[s]);
    for (int l = 0; l < C; ++l) a[l] = u[l];
    for (std::uint32_t k = split; k < end; ++k) {
      const double* m = message.data() + c.edge[k] * Cz;  // M_{t→s}, t higher: of the last backward pass
      for (int l = 0; l < C; ++l) a[l] += m[l];
    }
    for (int l = 0; l < C; ++l) d[l] = a[l];
    for (std::uint32_t k = begin; k < split; ++k) {
      const double* m = message.data() + c.edge[k] * Cz;  // M_{t→s}, t lower: of this pass
      for (int l = 0; l < C; ++l) d[l] += m[l];
    }
    // The label, given those of the lower neighbours: the true pair terms for them.
    for (std::uint32_t k = begin; k < split; ++k) a[x[c.site[k]]] -= c.weight[c.edge[k]];
    int best = 0;
    double amin = a[0], dmin = d[0];
    for (int l = 1; l < C; ++l) {
      const bool lower = a[l] < amin;
      best = lower ? l : best;
      amin = lower ? a[l] : amin;
      dmin = std::min(dmin, d[l]);
    }
    x[s] = static_cast<Label>(best);
    double site_energy = u[best];  // with the pair terms to the lower neighbours
    for (std::uint32_t k = begin; k < split; ++k)
      if (x[c.site[k]] == best) site_energy -= c.weight[c.edge[k]];
    p.energy += site_energy;

    const std::uint32_t chains = sh.chains[s], higher = end - split;
    const double gamma = sh.gamma[s];
    double shifts = 0.0;  // this site's share of the bound, added at once (fewer long double sums)
    for (std::uint32_t k = split; k < end; ++k) {
      double* m = message.data() + c.edge[k] * Cz;
      for (int l = 0; l < C; ++l) h[l] = gamma * d[l] - m[l];
      shifts += potts_message<K>(h, c.weight[c.edge[k]], C, m);  // now M_{s→t}
    }
    p.forward_bound += static_cast<long double>(chains - higher) * gamma * dmin + shifts;
  }
  for (SiteIndex s = static_cast<SiteIndex>(n); s-- > 0;) {
    const std::uint32_t begin = c.offsets[s], split = begin + c.lower[s], end = c.offsets[s + 1];
    const double* u = energy.unary_row(c.site_of[s]);
    for (int l = 0; l < C; ++l) d[l] = u[l];
    for (std::uint32_t k = begin; k < end; ++k) {
      const double* m = message.data() + c.edge[k] * Cz;
      for (int l = 0; l < C; ++l) d[l] += m[l];
    }
    double dmin = d[0];
    for (int l = 1; l < C; ++l) dmin = std::min(dmin, d[l]);
    const std::uint32_t chains = sh.chains[s], lower = split - begin;
    const double gamma = sh.gamma[s];
    double shifts = 0.0;
    for (std::uint32_t k = begin; k < split; ++k) {
      double* m = message.data() + c.edge[k] * Cz;
      for (int l = 0; l < C; ++l) h[l] = gamma * d[l] - m[l];
      shifts += potts_message<K>(h, c.weight[c.edge[k]], C, m);  // now M_{s→t}, t lower
    }
    p.backward_bound += static_cast<long double>(chains - lower) * gamma * dmin + shifts;
  }
  return p;
}

Pass iterate_any(const Energy& energy, const Chains& c, const Shares& sh, std::vector<double>& message, Labelling& x) {
  switch (energy.labels()) {
    case 2: return iterate<2>(energy, c, sh, message, x);
    case 3: return iterate<3>(energy, c, sh, message, x);
    case 4: return iterate<4>(energy, c, sh, message, x);
    case 5: return iterate<5>(energy, c, sh, message, x);
    case 6: return iterate<6>(energy, c, sh, message, x);
    case 7: return iterate<7>(energy, c, sh, message, x);
    case 8: return iterate<8>(energy, c, sh, message, x);
    default: return iterate<0>(energy, c, sh, message, x);
  }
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
  if (!(o.tolerance >= 0.0) || !(o.stall_fraction >= 0.0)) throw Error("trws tolerances must be >= 0");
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

  const Shares shares = shares_of(chains);
  std::vector<double> message(chains.weight.size() * static_cast<std::size_t>(C), 0.0);
  Labelling x(n, 0), previous(n, 0), labels(n, 0);  // x by position, labels by site
  double best_energy = infinity;
  std::vector<double> best_bounds;  // the highest bound after each iteration
  double best_bound = -infinity;
  for (int iteration = 1; iteration <= o.max_iterations; ++iteration) {
    const Pass pass = iterate_any(energy, chains, shares, message, x);
    const double e = static_cast<double>(pass.energy);
    const double bound = static_cast<double>(std::max(pass.forward_bound, pass.backward_bound));
    std::size_t changes = 0;
    for (std::size_t s = 0; s < n; ++s) changes += x[s] != previous[s];
    previous = x;
    for (std::size_t p = 0; p < n; ++p) labels[chains.site_of[p]] = x[p];
    if (e < best_energy) best_energy = e, result.labels = labels;
    best_bound = std::max(best_bound, bound);
    best_bounds.push_back(best_bound);
    result.energy_trace.push_back(e);
    result.bound_trace.push_back(bound);
    result.iterations = iteration;
    if (o.on_sweep && !o.on_sweep(SweepInfo{iteration, o.max_iterations, 0.0, e, changes, &labels})) {
      result.stopped = true;
      break;
    }
    // The labelling to certify: the one given, else the best found.
    const double upper = o.upper_bound.value_or(best_energy);
    const double gap = upper - best_bound;
    if (gap <= o.tolerance * std::max(std::abs(upper), static_cast<double>(n))) break;
    if (iteration > o.stall_iterations &&
        best_bound - best_bounds[static_cast<std::size_t>(iteration - 1 - o.stall_iterations)] <=
            o.stall_fraction * gap)
      break;
  }
  if (result.labels.empty()) result.labels = unary_minimum(energy);  // no iteration ran
  result.energy = energy.total(result.labels);
  result.lower_bound = result.iterations > 0 ? best_bound : -infinity;
  return result;
}

}  // namespace mrf
