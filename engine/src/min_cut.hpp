// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>

#include "huge_pages.hpp"

namespace mrf::detail {

// Minimum s–t cut of a network over a symmetric adjacency in compressed rows,
// by augmenting paths in two search trees grown from the terminals and kept
// between augmentations (Boykov & Kolmogorov, "An experimental comparison of
// min-cut/max-flow algorithms for energy minimization in vision", PAMI 2004).
//
// The network: nodes 0..n−1; node i's arcs are the entries e in
// [offsets[i], offsets[i + 1]), arc e going from i to heads[e], and mates[e]
// the entry of the reverse arc (heads[e] → i). The caller sets, before
// solve():
//   residual()[e] ≥ 0  the capacity of arc e;
//   terminal()[i]      > 0: capacity of source → i; < 0: capacity of i → sink.
// solve() pushes a maximum flow, leaving the residual capacities in both
// arrays, and sink_side(i) then tells whether i lies outside the set of nodes
// the source reaches in the residual network: that set is the same for every
// maximum flow, so the cut is the one whose sink side is largest.
//
// The arrays are the network's only memory besides 28 bytes per node: the
// adjacency is the caller's (a SiteGraph's rows serve unchanged), and both
// arrays are reused from one solve to the next.
class MinCut {
 public:
  MinCut(std::size_t nodes, const std::uint32_t* offsets, const std::uint32_t* heads, const std::uint32_t* mates);
  MinCut(const MinCut&) = delete;  // a copy's array pointers would point into the original
  MinCut& operator=(const MinCut&) = delete;

  double* residual() { return residual_; }
  double* terminal() { return terminal_; }
  void solve();
  // The cut of solve(), the nodes split into ranges of consecutive indices
  // of about part_nodes each (none below 2 part_nodes nodes): every range's
  // flow is pushed alone, `threads` ranges at a time, with the arcs between
  // ranges held at zero; then those arcs get their capacities back and
  // solve_again() finishes. Where the numbering has locality (neighbours
  // close in index, as after a breadth-first renumbering) few arcs join
  // ranges and most of the work is parallel. The flow differs from solve()'s,
  // so with inexact capacities the two cuts may differ where their costs tie
  // to within rounding; the ranges depend on the node count only, so the
  // flow, and the rounding it leaves for later solves, is the same on any
  // number of threads. If it throws (out of memory), the capacities must be
  // set again before the next solve.
  static constexpr std::size_t default_part_nodes = std::size_t{1} << 18;
  void solve(int threads, std::size_t part_nodes = default_part_nodes);
  bool sink_side(std::size_t i) const { return nodes_[i].tree != kSourceTree; }

  // After a solve, the network changed by small amounts, solved again from
  // the flow and search trees of the last (Kohli & Torr, "Dynamic graph cuts
  // for efficient inference in Markov random fields", PAMI 2007):
  // change_terminal and change_arc add to the capacities, then solve_again()
  // gives the same cut as solve() on the changed network.
  //
  // change_arc(e, de, dm) adds de to the capacity of arc e and dm to that of
  // its reverse (the sums must stay ≥ 0). Where the flow already on an arc
  // exceeds its new capacity, the excess is moved onto the two end nodes'
  // terminal capacities, which changes every cut by the same constant.
  void change_terminal(std::uint32_t i, double delta);
  void change_arc(std::uint32_t e, double de, double dm);
  void solve_again();

 private:
  static constexpr std::uint8_t kFree = 0, kSourceTree = 1, kSinkTree = 2;
  static constexpr std::uint32_t kNone = 0xffffffffu, kTerminal = 0xfffffffeu, kOrphan = 0xfffffffdu;
  static constexpr std::uint32_t kRestart = 0x80000000u;  // augmentations before solve_again() grows new trees

  struct Node {
    std::uint32_t parent;  // the entry of the arc to the parent (i → parent), kTerminal, kOrphan or kNone
    std::uint32_t next;    // the active queue's link: kNone when not queued, itself when last
    std::uint32_t stamp;   // the augmentation at which dist was last known true
    std::uint32_t dist;    // the number of arcs to the terminal, as of stamp
    std::uint8_t tree;
    std::uint8_t marked;   // changed since the last solve
  };

  // A search of nodes [begin, end) of `network`'s arrays, for solve(threads).
  MinCut(MinCut& network, std::uint32_t begin, std::uint32_t end);

  void activate(std::uint32_t i);
  std::uint32_t next_active();
  // The arc from the source tree to the sink tree found by growing from i,
  // or kNone when i's arcs offer none.
  std::uint32_t grow(std::uint32_t i);
  void augment(std::uint32_t bridge);
  void adopt();
  void make_orphan(std::uint32_t i);
  void mark(std::uint32_t i);
  // Grows the trees from the active nodes until no path is left.
  void run();
  // Whether arc e of a node of tree t can carry flow away from the source
  // side: for the source tree, from heads[e] into the node (e's mate), for
  // the sink tree, from the node into heads[e].
  bool carries(std::uint8_t t, std::uint32_t e) const {
    return (t == kSourceTree ? residual_[mates_[e]] : residual_[e]) > 0.0;
  }

  std::size_t n_;
  const std::uint32_t* offsets_;
  const std::uint32_t* heads_;
  const std::uint32_t* mates_;
  HugeVector<double> residual_store_;
  HugeVector<double> terminal_store_;
  HugeVector<Node> node_store_;
  // The arrays: this object's own, or those of the network a part search
  // works in.
  double* residual_;
  double* terminal_;
  Node* nodes_;
  std::uint32_t begin_ = 0, end_;  // the nodes solve() starts from
  std::uint32_t first_ = kNone, last_ = kNone;  // the active queue
  HugeVector<std::uint32_t> orphans_;
  HugeVector<std::uint32_t> marked_;
  std::uint32_t time_ = 0;
};

}  // namespace mrf::detail
