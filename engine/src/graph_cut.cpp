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

#include <mrf/error.hpp>
#include <mrf/detail/parallel.hpp>
#include <mrf/site_order.hpp>

#include "clique_relations.hpp"
#include "huge_pages.hpp"
#include "min_cut.hpp"

namespace mrf {
namespace {

// The Potts model of an Energy, rearranged for α-expansion moves by minimum
// cut: U(x) = Σ_s u_s(x_s) − Σ_{s<t} w_st δ(x_s, x_t) + constant, with
// w_st = 2 (β T_st + β₂ P_st) ≥ 0, T_st, P_st the (weighted) multiplicities of
// the relation (see Energy).
//
// The network of a move has an arc for every entry of the graph's rows
// (min_cut.hpp), so its shape is fixed and only its capacities change from
// move to move. The max-flow walks it through neighbour links; on a graph
// whose numbering has no locality (has_poor_locality: subdivided, merged or
// shuffled meshes) every step of that walk would be a cache miss, so such a
// graph's sites are renumbered breadth first (site_order.hpp), and the unary
// table and the rows are copied in that internal order. label() has usually
// renumbered already: then the internal order is the input's, and the cut
// reads the Energy's unary table and the graph's own rows instead of copying
// them.
class ExpansionCut {
 public:
  ExpansionCut(const Energy& energy, int threads)
      : n_(energy.graph().size()),
        threads_(threads),
        labels_(energy.labels()),
        beta_(energy.beta()),
        beta2_(energy.beta2()),
        graph_(energy.graph()),
        unary_(energy.unary_row(0)),
        offsets_(graph_.neighbour_offsets().data()),
        heads_(graph_.neighbour_sites().data()) {
    const SiteGraph& g = graph_;
    if (n_ >= static_cast<std::size_t>(std::numeric_limits<int>::max()) ||
        g.neighbour_sites().size() >= static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw Error("graph too large for the cut-based optimizers");
    if (has_poor_locality(g)) renumber(energy);
    // Rows are sorted by neighbour: each arc's reverse is found by bisection.
    const std::size_t entries = n_ == 0 ? 0 : offsets_[n_];
    mates_.resize(entries);
    for (std::size_t i = 0; i < n_; ++i)
      for (std::uint32_t e = offsets_[i]; e < offsets_[i + 1]; ++e) {
        const SiteIndex j = heads_[e];
        if (j < i) continue;
        const SiteIndex* row = heads_ + offsets_[j];
        const SiteIndex* f = std::lower_bound(row, heads_ + offsets_[j + 1], static_cast<SiteIndex>(i));
        mates_[e] = static_cast<std::uint32_t>(f - heads_);
        mates_[mates_[e]] = e;
      }
    moved_.assign(n_, 0);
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
    if (moves_.empty()) moves_.resize(std::min<std::size_t>(static_cast<std::size_t>(labels_), kKept + 1));
    const bool kept = alpha < kKept;
    Move& move = moves_[kept ? alpha : kKept];
    if (!kept || !move.cut) {
      if (!move.cut) move.cut = std::make_unique<detail::MinCut>(n_, offsets_, heads_, mates_.data());
      double* capacity = move.cut->residual();
      double* terminal = move.cut->terminal();
      const std::size_t workers = detail::worker_count(threads_, n_ / kChunk + 1);
      detail::for_chunks(n_, kChunk, workers, [&](std::size_t begin, std::size_t end, std::size_t, std::size_t) {
        for (std::size_t i = begin; i < end; ++i) {
          terminal[i] = terminal_capacity(x, i, alpha);
          for (std::uint32_t e = offsets_[i]; e < offsets_[i + 1]; ++e)
            capacity[e] = arc_capacity(x, i, heads_[e], weight(e), alpha);
        }
      });
      move.cut->solve(threads_);
    } else {
      update(x, alpha, move);
      move.cut->solve_again();
    }
    if (kept) move.labels = x;
    detail::MinCut& cut = *move.cut;
    for (std::size_t i = 0; i < n_; ++i)
      if (x[i] != alpha && cut.sink_side(i)) changed.push_back(static_cast<SiteIndex>(i));
    if (changed.empty()) return 0.0;

    double delta = 0.0;
    for (const SiteIndex i : changed) {
      delta += unary_[static_cast<std::size_t>(i) * labels_ + alpha] - unary_[static_cast<std::size_t>(i) * labels_ + x[i]];
      moved_[i] = 1;
    }
    for (std::size_t i = 0; i < n_; ++i) {
      const Label p = x[i], y = moved_[i] ? alpha : p;
      for (std::uint32_t e = offsets_[i]; e < offsets_[i + 1]; ++e) {
        const SiteIndex j = heads_[e];
        if (j <= i || (!moved_[i] && !moved_[j])) continue;
        const double w = weight(e);
        if (!(w > 0.0)) continue;
        const Label q = x[j], z = moved_[j] ? alpha : q;
        delta += w * (static_cast<double>(p == q) - static_cast<double>(y == z));
      }
    }
    for (const SiteIndex i : changed) moved_[i] = 0;
    return delta;
  }

 private:
  static constexpr std::size_t kChunk = 16384;
  // Each label's move network, kept from one cycle to the next: its flow is
  // a maximum flow for `labels`, the labelling it was last solved for, and
  // the next move of the label starts from it, changed where the labelling
  // changed since (most sites keep their labels after the first cycle).
  // Labels from kKept on share one network, refilled for every move, so that
  // the cut's memory stays within kKept + 1 networks whatever C.
  static constexpr Label kKept = 4;
  struct Move {
    std::unique_ptr<detail::MinCut> cut;
    Labelling labels;
  };
  // w_st of a relation's multiplicities (NeighbourCliques or NeighbourWeights).
  template <class R>
  double weight_of(const R& r) const {
    return 2.0 * (beta_ * r.triples + beta2_ * r.pairs);
  }
  // w_st of row entry e.
  double weight(std::uint32_t e) const {
    if (!order_.empty()) return weights_[e];
    return graph_.weighted() ? weight_of(graph_.neighbour_weights()[e]) : weight_of(graph_.neighbour_cliques()[e]);
  }

  // The capacities of a move's network for labelling x (b_i = 1: i takes α,
  // on the sink side). terminal_capacity is E_i(1) − E_i(0), the part of the
  // binary energy that depends on b_i alone: paying E_i(1) cuts source → i.
  // The pair term −w δ(y_i, y_j) is, up to a constant, nothing if both are α;
  // −w b_i if only j is; w [b_i ≠ b_j] (capacity w each way) if both keep
  // one label; and −w b_i b_j = −w b_i + w b_i (1 − b_j) if all three labels
  // differ, for i the earlier site: a terminal term of i and capacity w on
  // j → i, cut when j keeps its label (source side) and i takes α. Each sum
  // runs along the row in order of neighbour.
  double terminal_capacity(const Labelling& x, std::size_t i, Label alpha) const {
    const Label p = x[i];
    if (p == alpha) return 0.0;
    double t = unary_[i * labels_ + alpha] - unary_[i * labels_ + p];
    for (std::uint32_t e = offsets_[i]; e < offsets_[i + 1]; ++e) {
      const SiteIndex j = heads_[e];
      const Label q = x[j];
      const double w = weight(e);
      if (w > 0.0 && (q == alpha || (p != q && j > i))) t -= w;
    }
    return t;
  }
  // The capacity of the arc i → j of weight w.
  static double arc_capacity(const Labelling& x, std::size_t i, SiteIndex j, double w, Label alpha) {
    const Label p = x[i], q = x[j];
    if (p == alpha || q == alpha || !(w > 0.0)) return 0.0;
    return p == q || j < i ? w : 0.0;
  }

  // A move's network as of labelling `move.labels`, changed to x: the sites
  // whose label changed and their neighbours have new terminal capacities,
  // the arcs at the changed sites new capacities.
  void update(const Labelling& x, Label alpha, Move& move) {
    const Labelling& old = move.labels;
    detail::MinCut& cut = *move.cut;
    touched_.clear();
    const auto touch = [&](SiteIndex i) {
      if (!moved_[i]) moved_[i] = 1, touched_.push_back(i);
    };
    for (std::size_t i = 0; i < n_; ++i) {
      if (x[i] == old[i]) continue;
      touch(static_cast<SiteIndex>(i));
      for (std::uint32_t e = offsets_[i]; e < offsets_[i + 1]; ++e) {
        const SiteIndex j = heads_[e];
        touch(j);
        if (x[j] != old[j] && j < i) continue;  // done from j's row
        const double w = weight(e);
        const double de = arc_capacity(x, i, j, w, alpha) - arc_capacity(old, i, j, w, alpha);
        const double dm = arc_capacity(x, j, i, w, alpha) - arc_capacity(old, j, i, w, alpha);
        if (de != 0.0 || dm != 0.0) cut.change_arc(e, de, dm);
      }
    }
    for (const SiteIndex i : touched_) {
      moved_[i] = 0;
      const double d = terminal_capacity(x, i, alpha) - terminal_capacity(old, i, alpha);
      if (d != 0.0) cut.change_terminal(i, d);
    }
  }

  // The internal order breadth first, with the rows (sorted by position) and
  // the unary table copied in it.
  void renumber(const Energy& energy) {
    const SiteGraph& g = graph_;
    const std::vector<SiteIndex> bfs = breadth_first_order(g);
    order_.assign(bfs.begin(), bfs.end());
    detail::HugeVector<SiteIndex> position(n_);
    for (SiteIndex i = 0; i < n_; ++i) position[order_[i]] = i;
    // Relations are symmetric (SiteGraph sums a relation's clique weights in
    // clique order from either end), so a relation has the same weight in
    // both its rows.
    own_offsets_.resize(n_ + 1);
    own_offsets_[0] = 0;
    own_heads_.reserve(g.neighbour_sites().size());
    weights_.reserve(g.neighbour_sites().size());
    detail::with_relations(g, [&](const auto* relations) {
      for (SiteIndex i = 0; i < n_; ++i) {
        const SiteIndex s = order_[i];
        const auto neighbours = g.neighbours(s);
        const auto* cliques = relations + g.neighbour_offsets()[s];
        const std::size_t row = own_heads_.size();
        for (std::size_t k = 0; k < neighbours.size(); ++k) {
          // Insertion by position (rows are short).
          own_heads_.push_back(position[neighbours[k]]);
          weights_.push_back(weight_of(cliques[k]));
          for (std::size_t e = own_heads_.size() - 1; e > row && own_heads_[e - 1] > own_heads_[e]; --e)
            std::swap(own_heads_[e - 1], own_heads_[e]), std::swap(weights_[e - 1], weights_[e]);
        }
        own_offsets_[i + 1] = static_cast<std::uint32_t>(own_heads_.size());
      }
    });
    offsets_ = own_offsets_.data();
    heads_ = own_heads_.data();
    unary_copy_.resize(n_ * static_cast<std::size_t>(labels_));
    for (std::size_t i = 0; i < n_; ++i) {
      const double* row = energy.unary_row(order_[i]);
      std::copy(row, row + labels_, unary_copy_.begin() + static_cast<std::ptrdiff_t>(i * labels_));
    }
    unary_ = unary_copy_.data();
  }

  std::size_t n_;
  int threads_;
  int labels_;
  double beta_, beta2_;
  const SiteGraph& graph_;
  const double* unary_;            // n by C, internal order: the Energy's table or unary_copy_
  const std::uint32_t* offsets_;   // n + 1, internal order: the graph's rows or own_offsets_
  const SiteIndex* heads_;         // their entries: the graph's or own_heads_
  // Fresh buffers of up to tens of megabytes: huge pages (huge_pages.hpp).
  // The first five are empty when the internal order is the input's.
  detail::HugeVector<SiteIndex> order_;          // internal position → site
  detail::HugeVector<std::uint32_t> own_offsets_;
  detail::HugeVector<SiteIndex> own_heads_;
  detail::HugeVector<double> weights_;           // w_st of each entry of own rows
  detail::HugeVector<double> unary_copy_;        // n by C
  detail::HugeVector<std::uint32_t> mates_;      // the entry of each entry's reverse
  detail::HugeVector<std::uint8_t> moved_;       // n: per-move scratch, all 0 between moves
  std::vector<Move> moves_;
  std::vector<SiteIndex> touched_;               // update() scratch
};

}  // namespace

void check_cut_representable(const Energy& energy) {
  if (energy.beta() < 0.0 || energy.beta2() < 0.0)
    throw Error("the cut-based optimizers need beta >= 0 and beta2 >= 0 (attractive Potts cliques); got beta = " +
                std::to_string(energy.beta()) + ", beta2 = " + std::to_string(energy.beta2()));
}

OptimizeResult minimize_exact(const Energy& energy, int threads) {
  check_cut_representable(energy);
  const int C = energy.labels();
  if (C > 2)
    throw Error("the exact optimizer handles C <= 2 labels (got " + std::to_string(C) + "); use expansion");
  const std::size_t n = energy.graph().size();
  OptimizeResult result;
  result.labels.assign(n, 0);
  if (C == 2) {
    // The two-label problem is the expansion of label 1 from all 0.
    ExpansionCut cut(energy, threads);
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
  ExpansionCut cut(energy, o.threads);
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
