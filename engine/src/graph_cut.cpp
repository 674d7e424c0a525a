// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/graph_cut.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

// Kolmogorov's max-flow (libmaxflow-dev) is a class template whose
// definitions come as a source file: they are instantiated for double
// capacities in this file only, so the library needs no link dependency.
#include <maxflow/graph.h>
#include <maxflow/graph.cpp>

#include <mrf/error.hpp>
#include <mrf/site_order.hpp>

#include "clique_relations.hpp"
#include "huge_pages.hpp"

namespace mrf {
namespace {

using FlowGraph = maxflow::Graph<double, double, double>;

[[noreturn]] void flow_failed(const char* message) { throw Error(std::string("minimum cut: ") + message); }

// The Potts model of an Energy, rearranged for α-expansion moves by minimum
// cut: U(x) = Σ_s u_s(x_s) − Σ_{s<t} w_st δ(x_s, x_t) + constant, with
// w_st = 2 (β T_st + β₂ P_st) ≥ 0, T_st, P_st the (weighted) multiplicities of
// the relation (see Energy).
//
// The max-flow walks the network through neighbour links; on a graph whose
// numbering has no locality (has_poor_locality: subdivided, merged or
// shuffled meshes) every step of that walk would be a cache miss, so such a
// graph's sites are renumbered breadth first (site_order.hpp), and the unary
// table and the relations (each once, in the row of its earlier endpoint,
// w_st > 0 only) are copied in that internal order. label() has usually
// renumbered already: then the internal order is the input's, and the cut
// reads the Energy's unary table and the graph's own rows, which hold each
// relation in both endpoints' rows (the later endpoint's entry is skipped),
// instead of copying them.
class ExpansionCut {
 public:
  explicit ExpansionCut(const Energy& energy)
      : n_(energy.graph().size()),
        labels_(energy.labels()),
        beta_(energy.beta()),
        beta2_(energy.beta2()),
        graph_(energy.graph()),
        unary_(energy.unary_row(0)) {
    const SiteGraph& g = graph_;
    const std::size_t relations = g.neighbour_sites().size() / 2;
    if (n_ >= static_cast<std::size_t>(std::numeric_limits<int>::max()) ||
        relations >= static_cast<std::size_t>(std::numeric_limits<int>::max() / 2))
      throw Error("graph too large for the cut-based optimizers");
    if (has_poor_locality(g)) renumber(energy);
    terminal_.resize(n_);
    moved_.assign(n_, 0);
    // The arcs past those a move adds are never touched, so sizing the network
    // for every relation costs address space, not memory.
    if (n_ > 0)
      flow_ = std::make_unique<FlowGraph>(static_cast<int>(n_), static_cast<int>(std::max<std::size_t>(relations, 1)),
                                          flow_failed);
  }

  std::size_t size() const { return n_; }
  // The site at internal position i.
  SiteIndex site(SiteIndex i) const { return order_.empty() ? i : order_[i]; }
  Labelling to_internal(const Labelling& x) const {
    if (order_.empty()) return x;
    Labelling xi(n_);
    for (std::size_t i = 0; i < n_; ++i) xi[i] = x[order_[i]];
    return xi;
  }

  // The optimal α-expansion of x (internal order): on return `changed` holds
  // the positions that take α (ascending, none already α), and the result is
  // U(after) − U(x). Of several optimal moves it is the one that moves the
  // most sites: binary variable b_i = 1 (take α) on the sink side of the cut,
  // which is everything the source cannot reach in the final residual network,
  // a set every maximum flow gives alike.
  double expand(const Labelling& x, Label alpha, std::vector<SiteIndex>& changed) {
    changed.clear();
    if (n_ == 0) return 0.0;
    FlowGraph& g = *flow_;
    g.reset();
    g.add_node(static_cast<int>(n_));
    // terminal_[i] = E_i(1) − E_i(0), the unary part of the binary energy.
    for (std::size_t i = 0; i < n_; ++i)
      terminal_[i] = x[i] == alpha ? 0.0 : unary_[i * labels_ + alpha] - unary_[i * labels_ + x[i]];
    // −w δ(y_i, y_j) as a function of (b_i, b_j), up to a constant.
    for (std::size_t i = 0; i < n_; ++i) {
      const Label p = x[i];
      for_each_later(i, [&](SiteIndex j, double w) {
        const Label q = x[j];
        if (p == alpha) {
          if (q != alpha) terminal_[j] -= w;  // −w b_j
        } else if (q == alpha) {
          terminal_[i] -= w;  // −w b_i
        } else if (p == q) {
          g.add_edge(static_cast<int>(i), static_cast<int>(j), w, w);  // w [b_i ≠ b_j]
        } else {
          // −w b_i b_j = −w b_i + w b_i (1 − b_j): the edge j → i is cut
          // when j keeps its label (source side) and i takes α (sink side).
          terminal_[i] -= w;
          g.add_edge(static_cast<int>(i), static_cast<int>(j), 0.0, w);
        }
      });
    }
    // Paying E_i(1) means i is on the sink side: the source → i edge is cut.
    for (std::size_t i = 0; i < n_; ++i)
      if (const double d = terminal_[i]; d != 0.0)
        g.add_tweights(static_cast<int>(i), std::max(d, 0.0), std::max(-d, 0.0));
    g.maxflow();
    for (std::size_t i = 0; i < n_; ++i)
      if (x[i] != alpha && g.what_segment(static_cast<int>(i), FlowGraph::SINK) == FlowGraph::SINK)
        changed.push_back(static_cast<SiteIndex>(i));
    if (changed.empty()) return 0.0;

    double delta = 0.0;
    for (const SiteIndex i : changed) {
      delta += unary_[static_cast<std::size_t>(i) * labels_ + alpha] - unary_[static_cast<std::size_t>(i) * labels_ + x[i]];
      moved_[i] = 1;
    }
    for (std::size_t i = 0; i < n_; ++i) {
      const Label p = x[i], y = moved_[i] ? alpha : p;
      for_each_later(i, [&](SiteIndex j, double w) {
        if (!moved_[i] && !moved_[j]) return;
        const Label q = x[j], z = moved_[j] ? alpha : q;
        delta += w * (static_cast<double>(p == q) - static_cast<double>(y == z));
      });
    }
    for (const SiteIndex i : changed) moved_[i] = 0;
    return delta;
  }

 private:
  // w_st of a relation's multiplicities (NeighbourCliques or NeighbourWeights).
  template <class R>
  double weight(const R& r) const {
    return 2.0 * (beta_ * r.triples + beta2_ * r.pairs);
  }

  // f(j, w) for every relation of position i with a later position j and
  // w > 0, by increasing j.
  template <class F>
  void for_each_later(std::size_t i, F&& f) const {
    if (!order_.empty()) {
      for (std::uint32_t e = offsets_[i]; e < offsets_[i + 1]; ++e) f(later_[e], weights_[e]);
      return;
    }
    // The graph's rows are sorted by neighbour.
    const std::uint32_t* offsets = graph_.neighbour_offsets().data();
    const SiteIndex* neighbours = graph_.neighbour_sites().data();
    const bool weighted = graph_.weighted();
    const NeighbourCliques* counts = graph_.neighbour_cliques().data();
    const NeighbourWeights* sums = graph_.neighbour_weights().data();
    for (std::uint32_t e = offsets[i]; e < offsets[i + 1]; ++e) {
      const SiteIndex j = neighbours[e];
      if (j <= i) continue;
      const double w = weighted ? weight(sums[e]) : weight(counts[e]);
      if (w > 0.0) f(j, w);
    }
  }

  // The internal order breadth first, with the unary table and the relations
  // copied in it.
  void renumber(const Energy& energy) {
    const SiteGraph& g = graph_;
    const std::vector<SiteIndex> bfs = breadth_first_order(g);
    order_.assign(bfs.begin(), bfs.end());
    detail::HugeVector<SiteIndex> position(n_);
    for (SiteIndex i = 0; i < n_; ++i) position[order_[i]] = i;
    // Relations are symmetric (SiteGraph sums a relation's clique weights in
    // clique order from either end), so each is read from the row of its
    // earlier position, in internal order: the rows are written in sequence.
    offsets_.resize(n_ + 1);
    offsets_[0] = 0;
    later_.reserve(g.neighbour_sites().size() / 2);
    weights_.reserve(g.neighbour_sites().size() / 2);
    detail::with_relations(g, [&](const auto* relations) {
      for (SiteIndex i = 0; i < n_; ++i) {
        const SiteIndex s = order_[i];
        const auto neighbours = g.neighbours(s);
        const auto* cliques = relations + g.neighbour_offsets()[s];
        const std::size_t row = later_.size();
        for (std::size_t k = 0; k < neighbours.size(); ++k) {
          const SiteIndex j = position[neighbours[k]];
          if (j <= i) continue;
          const double w = weight(cliques[k]);
          if (!(w > 0.0)) continue;
          // Insertion by later position (rows are short).
          later_.push_back(j);
          weights_.push_back(w);
          for (std::size_t e = later_.size() - 1; e > row && later_[e - 1] > later_[e]; --e)
            std::swap(later_[e - 1], later_[e]), std::swap(weights_[e - 1], weights_[e]);
        }
        offsets_[i + 1] = static_cast<std::uint32_t>(later_.size());
      }
    });
    unary_copy_.resize(n_ * static_cast<std::size_t>(labels_));
    for (std::size_t i = 0; i < n_; ++i) {
      const double* row = energy.unary_row(order_[i]);
      std::copy(row, row + labels_, unary_copy_.begin() + static_cast<std::ptrdiff_t>(i * labels_));
    }
    unary_ = unary_copy_.data();
  }

  std::size_t n_;
  int labels_;
  double beta_, beta2_;
  const SiteGraph& graph_;
  const double* unary_;  // n by C, internal order: the Energy's table or unary_copy_
  // Fresh buffers of up to tens of megabytes: huge pages (huge_pages.hpp).
  // The first five are empty when the internal order is the input's.
  detail::HugeVector<SiteIndex> order_;          // internal position → site
  detail::HugeVector<std::uint32_t> offsets_;    // n + 1: the relations of position i, to later positions
  detail::HugeVector<SiteIndex> later_;          // their later position
  detail::HugeVector<double> weights_;           // their w > 0
  detail::HugeVector<double> unary_copy_;        // n by C
  detail::HugeVector<double> terminal_;          // n: per-move scratch
  detail::HugeVector<std::uint8_t> moved_;       // n: per-move scratch, all 0 between moves
  std::unique_ptr<FlowGraph> flow_;       // nodes and arcs allocated once, refilled per move
};

}  // namespace

void check_cut_representable(const Energy& energy) {
  if (energy.beta() < 0.0 || energy.beta2() < 0.0)
    throw Error("the cut-based optimizers need beta >= 0 and beta2 >= 0 (attractive Potts cliques); got beta = " +
                std::to_string(energy.beta()) + ", beta2 = " + std::to_string(energy.beta2()));
}

OptimizeResult minimize_exact(const Energy& energy) {
  check_cut_representable(energy);
  const int C = energy.labels();
  if (C > 2)
    throw Error("the exact optimizer handles C <= 2 labels (got " + std::to_string(C) + "); use expansion");
  const std::size_t n = energy.graph().size();
  OptimizeResult result;
  result.labels.assign(n, 0);
  if (C == 2) {
    // The two-label problem is the expansion of label 1 from all 0.
    ExpansionCut cut(energy);
    std::vector<SiteIndex> ones;
    cut.expand(Labelling(n, 0), 1, ones);
    for (const SiteIndex i : ones) result.labels[cut.site(i)] = 1;
  }
  result.energy = energy.total(result.labels);
  result.trace = {result.energy};
  result.sweeps = 1;
  return result;
}

OptimizeResult alpha_expansion(const Energy& energy, Labelling x, const ExpansionOptions& o) {
  check_cut_representable(energy);
  energy.check(x);
  const int C = energy.labels();
  OptimizeResult result;
  double current = energy.total(x);
  ExpansionCut cut(energy);
  Labelling xi = cut.to_internal(x);
  std::vector<SiteIndex> changed;
  // An α-expansion of x from which no α-move improves stays so until x
  // changes, and so does its own result (every α-move from it is an α-move
  // from the x it came from): such a cut is skipped, which saves the last
  // cycle's C cuts that only confirm the local optimum.
  std::vector<std::size_t> tried_at(static_cast<std::size_t>(C), SIZE_MAX);  // x's version at alpha's last cut
  std::size_t version = 0;
  for (int cycle = 1; cycle <= o.max_cycles; ++cycle) {
    bool improved = false;
    std::size_t changes = 0;
    for (int alpha = 0; alpha < C; ++alpha) {
      if (tried_at[alpha] == version) continue;
      const Label a = static_cast<Label>(alpha);
      const double delta = cut.expand(xi, a, changed);
      // Accept strict improvements only: guards against rounding in the flow.
      if (delta < -1e-12 * std::max(1.0, std::abs(current))) {
        for (const SiteIndex i : changed) xi[i] = a, x[cut.site(i)] = a;
        changes += changed.size();
        current += delta;
        improved = true;
        ++version;
      }
      tried_at[alpha] = version;
    }
    result.trace.push_back(current);
    result.sweeps = cycle;
    if (o.on_sweep && !o.on_sweep(SweepInfo{cycle, o.max_cycles, 0.0, current, changes, &x})) {
      result.stopped = true;
      break;
    }
    if (!improved) break;
  }
  // The trace sums the moves' changes; its last entry is the recomputed U.
  result.energy = energy.total(x);
  if (!result.trace.empty()) result.trace.back() = result.energy;
  result.labels = std::move(x);
  return result;
}

}  // namespace mrf
