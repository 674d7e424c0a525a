// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/icm.hpp>

#include <type_traits>

#include <mrf/error.hpp>

#include "clique_relations.hpp"

namespace mrf {

namespace {

// ICM on the relations' multiplicities (clique_relations.hpp).
template <class Relation>
OptimizeResult icm_on(const Energy& energy, const Relation* relations, Labelling x, const IcmOptions& o) {
  using Sum = std::conditional_t<std::is_same_v<Relation, NeighbourWeights>, double, long>;
  const SiteGraph& g = energy.graph();
  const SiteIndex n = static_cast<SiteIndex>(energy.graph().size());
  const int C = energy.labels();
  const double two_beta = 2.0 * energy.beta(), two_beta2 = 2.0 * energy.beta2();
  std::vector<Sum> agree3(static_cast<std::size_t>(C)), agree2(static_cast<std::size_t>(C));
  OptimizeResult result;
  long double running = energy.total(x);
  for (int sweep = 1; sweep <= o.max_sweeps; ++sweep) {
    std::size_t changes = 0;
    for (SiteIndex s = 0; s < n; ++s) {
      std::fill(agree3.begin(), agree3.end(), 0);
      std::fill(agree2.begin(), agree2.end(), 0);
      const auto neighbours = g.neighbours(s);
      const Relation* cliques = relations + g.neighbour_offsets()[s];
      for (std::size_t k = 0; k < neighbours.size(); ++k) {
        const Label t = x[neighbours[k]];
        agree3[t] += cliques[k].triples;
        agree2[t] += cliques[k].pairs;
      }
      const double* u = energy.unary_row(s);
      auto local = [&](int l) {
        return u[l] - two_beta * static_cast<double>(agree3[l]) - two_beta2 * static_cast<double>(agree2[l]);
      };
      const Label cur = x[s];
      int best = cur;
      double best_e = local(cur);
      for (int l = 0; l < C; ++l) {
        const double e = local(l);
        if (e < best_e) best_e = e, best = l;
      }
      if (best != cur) {
        running += best_e - local(cur);
        x[s] = static_cast<Label>(best);
        ++changes;
      }
    }
    result.trace.push_back(static_cast<double>(running));
    result.sweeps = sweep;
    if (o.on_sweep && !o.on_sweep(SweepInfo{sweep, o.max_sweeps, 0.0, static_cast<double>(running), changes, &x})) {
      result.stopped = true;
      break;
    }
    if (changes == 0) break;
  }
  result.energy = energy.total(x);
  result.labels = std::move(x);
  return result;
}

}  // namespace

OptimizeResult icm(const Energy& energy, Labelling x, const IcmOptions& o) {
  energy.check(x);
  if (o.max_sweeps < 0) throw Error("ICM sweeps must be >= 0");
  return detail::with_relations(energy.graph(), [&](const auto* relations) {
    return icm_on(energy, relations, std::move(x), o);
  });
}

}  // namespace mrf
