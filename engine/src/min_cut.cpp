// SPDX-License-Identifier: GPL-3.0-or-later
#include "min_cut.hpp"

#include <algorithm>
#include <utility>
#include <vector>

#include <mrf/detail/parallel.hpp>

namespace mrf::detail {

MinCut::MinCut(std::size_t nodes, const std::uint32_t* offsets, const std::uint32_t* heads, const std::uint32_t* mates)
    : n_(nodes),
      offsets_(offsets),
      heads_(heads),
      mates_(mates),
      residual_store_(nodes == 0 ? 0 : offsets[nodes]),
      terminal_store_(nodes),
      node_store_(nodes),
      residual_(residual_store_.data()),
      terminal_(terminal_store_.data()),
      nodes_(node_store_.data()),
      end_(static_cast<std::uint32_t>(nodes)) {}

MinCut::MinCut(MinCut& network, std::uint32_t begin, std::uint32_t end)
    : n_(network.n_),
      offsets_(network.offsets_),
      heads_(network.heads_),
      mates_(network.mates_),
      residual_(network.residual_),
      terminal_(network.terminal_),
      nodes_(network.nodes_),
      begin_(begin),
      end_(end) {}

void MinCut::activate(std::uint32_t i) {
  Node& v = nodes_[i];
  if (v.next != kNone) return;
  v.next = i;
  if (last_ == kNone)
    first_ = i;
  else
    nodes_[last_].next = i;
  last_ = i;
}

std::uint32_t MinCut::next_active() {
  while (first_ != kNone) {
    const std::uint32_t i = first_;
    Node& v = nodes_[i];
    first_ = v.next == i ? kNone : v.next;
    if (first_ == kNone) last_ = kNone;
    v.next = kNone;
    if (v.tree != kFree) return i;
  }
  return kNone;
}

void MinCut::make_orphan(std::uint32_t i) {
  nodes_[i].parent = kOrphan;
  orphans_.push_back(i);
}

std::uint32_t MinCut::grow(std::uint32_t i) {
  const Node& v = nodes_[i];
  const std::uint8_t t = v.tree;
  for (std::uint32_t e = offsets_[i]; e < offsets_[i + 1]; ++e) {
    // Flow leaves the source side: from i into j in the source tree, from j
    // into i in the sink tree.
    if (!((t == kSourceTree ? residual_[e] : residual_[mates_[e]]) > 0.0)) continue;
    const std::uint32_t j = heads_[e];
    Node& w = nodes_[j];
    if (w.tree == kFree) {
      w.tree = t;
      w.parent = mates_[e];
      w.stamp = v.stamp;
      w.dist = v.dist + 1;
      activate(j);
    } else if (w.tree != t) {
      return t == kSourceTree ? e : mates_[e];
    } else if (w.stamp <= v.stamp && w.dist > v.dist) {
      // A shorter way to the terminal for j.
      w.parent = mates_[e];
      w.stamp = v.stamp;
      w.dist = v.dist + 1;
    }
  }
  return kNone;
}

void MinCut::augment(std::uint32_t bridge) {
  // The bottleneck of source → … → s —bridge→ t → … → sink.
  const std::uint32_t s = heads_[mates_[bridge]];
  const std::uint32_t t = heads_[bridge];
  double flow = residual_[bridge];
  std::uint32_t i = s;
  for (std::uint32_t a; (a = nodes_[i].parent) != kTerminal; i = heads_[a]) flow = std::min(flow, residual_[mates_[a]]);
  flow = std::min(flow, terminal_[i]);
  for (i = t; nodes_[i].parent != kTerminal; i = heads_[nodes_[i].parent])
    flow = std::min(flow, residual_[nodes_[i].parent]);
  flow = std::min(flow, -terminal_[i]);

  // Push it; the arcs it saturates leave their child nodes orphans.
  residual_[bridge] -= flow;
  residual_[mates_[bridge]] += flow;
  for (i = s;;) {
    const std::uint32_t a = nodes_[i].parent;
    if (a == kTerminal) {
      terminal_[i] -= flow;
      if (!(terminal_[i] > 0.0)) make_orphan(i);
      break;
    }
    residual_[a] += flow;
    residual_[mates_[a]] -= flow;
    if (!(residual_[mates_[a]] > 0.0)) make_orphan(i);
    i = heads_[a];
  }
  for (i = t;;) {
    const std::uint32_t a = nodes_[i].parent;
    if (a == kTerminal) {
      terminal_[i] += flow;
      if (!(terminal_[i] < 0.0)) make_orphan(i);
      break;
    }
    residual_[mates_[a]] += flow;
    residual_[a] -= flow;
    if (!(residual_[a] > 0.0)) make_orphan(i);
    i = heads_[a];
  }
}

void MinCut::adopt() {
  ++time_;
  for (std::size_t k = 0; k < orphans_.size(); ++k) {
    const std::uint32_t i = orphans_[k];
    Node& v = nodes_[i];
    const std::uint8_t t = v.tree;
    // The neighbour of t that carries flow to i and lies closest to the
    // terminal through a chain of parents free of orphans.
    std::uint32_t best = kNone, best_dist = kNone;
    for (std::uint32_t e = offsets_[i]; e < offsets_[i + 1]; ++e) {
      if (!carries(t, e)) continue;
      std::uint32_t j = heads_[e];
      if (nodes_[j].tree != t) continue;
      std::uint32_t d = 0;
      for (;;) {
        Node& w = nodes_[j];
        if (w.stamp == time_) {
          d += w.dist;
          break;
        }
        ++d;
        if (w.parent == kTerminal) {
          w.stamp = time_;
          w.dist = 1;
          break;
        }
        if (w.parent == kOrphan) {
          d = kNone;
          break;
        }
        j = heads_[w.parent];
      }
      if (d == kNone) continue;
      if (d < best_dist) best = e, best_dist = d;
      // The chain is sound: remember the distances along it.
      for (j = heads_[e]; nodes_[j].stamp != time_; j = heads_[nodes_[j].parent]) {
        nodes_[j].stamp = time_;
        nodes_[j].dist = d--;
      }
    }
    if (best != kNone) {
      v.parent = best;
      v.stamp = time_;
      v.dist = best_dist + 1;
      continue;
    }
    // None: i leaves its tree. Neighbours that could reach it again become
    // active; its children become orphans.
    v.tree = kFree;
    v.parent = kNone;
    for (std::uint32_t e = offsets_[i]; e < offsets_[i + 1]; ++e) {
      // Through an arc empty both ways j can neither reach i nor hang from it.
      if (!(residual_[e] > 0.0) && !(residual_[mates_[e]] > 0.0)) continue;
      const std::uint32_t j = heads_[e];
      Node& w = nodes_[j];
      if (w.tree != t) continue;
      if (carries(t, e)) activate(j);
      if (w.parent != kTerminal && w.parent != kOrphan && heads_[w.parent] == i) make_orphan(j);
    }
  }
  orphans_.clear();
}

void MinCut::solve() {
  first_ = last_ = kNone;
  time_ = 0;
  orphans_.clear();
  marked_.clear();
  for (std::uint32_t i = begin_; i < end_; ++i) {
    Node& v = nodes_[i];
    v.next = kNone;
    v.stamp = 0;
    v.dist = 1;
    v.marked = 0;
    if (terminal_[i] > 0.0 || terminal_[i] < 0.0) {
      v.tree = terminal_[i] > 0.0 ? kSourceTree : kSinkTree;
      v.parent = kTerminal;
      activate(i);
    } else {
      v.tree = kFree;
      v.parent = kNone;
    }
  }
  run();
}

void MinCut::solve(int threads, std::size_t part_nodes) {
  const std::size_t parts = n_ / std::max<std::size_t>(part_nodes, 1);
  if (parts < 2) {
    solve();
    return;
  }
  const auto bound = [&](std::size_t p) {
    return static_cast<std::uint32_t>(static_cast<std::uint64_t>(n_) * p / parts);
  };
  const std::size_t workers = worker_count(threads, parts);
  // Every arc between two ranges is at zero before any range is solved (the
  // ones of positive capacity are held): a search reads the reverse residual
  // of its boundary arcs, which lie in the other range's rows. At zero both
  // ways, no search crosses them, so the searches touch disjoint nodes and
  // arcs.
  std::vector<std::vector<std::pair<std::uint32_t, double>>> held(parts);
  run_tasks(workers, parts, [&](std::size_t p, std::size_t) {
    const std::uint32_t begin = bound(p), end = bound(p + 1);
    for (std::uint32_t i = begin; i < end; ++i)
      for (std::uint32_t e = offsets_[i]; e < offsets_[i + 1]; ++e)
        if ((heads_[e] < begin || heads_[e] >= end) && residual_[e] > 0.0) {
          held[p].emplace_back(e, residual_[e]);
          residual_[e] = 0.0;
        }
  });
  std::vector<std::uint32_t> times(parts);
  run_tasks(workers, parts, [&](std::size_t p, std::size_t) {
    MinCut part(*this, bound(p), bound(p + 1));
    part.solve();
    times[p] = part.time_;
  });
  // The searches' trees and flows together are those of the network without
  // the held arcs; giving them back is a change that solve_again() takes up.
  first_ = last_ = kNone;
  orphans_.clear();
  marked_.clear();
  time_ = *std::max_element(times.begin(), times.end());
  for (const auto& arcs : held)
    for (const auto& [e, capacity] : arcs) change_arc(e, capacity, 0.0);
  solve_again();
}

void MinCut::run() {
  for (std::uint32_t i; (i = next_active()) != kNone;) {
    // Grow from i until its arcs are exhausted, augmenting at every path
    // found; i stays in its tree unless an adoption frees it.
    for (std::uint32_t bridge; nodes_[i].tree != kFree && (bridge = grow(i)) != kNone;) {
      augment(bridge);
      adopt();
    }
  }
}

void MinCut::mark(std::uint32_t i) {
  if (nodes_[i].marked) return;
  nodes_[i].marked = 1;
  marked_.push_back(i);
}

void MinCut::change_terminal(std::uint32_t i, double delta) {
  terminal_[i] += delta;
  mark(i);
}

void MinCut::change_arc(std::uint32_t e, double de, double dm) {
  const std::uint32_t m = mates_[e], i = heads_[m], j = heads_[e];
  double re = residual_[e] + de, rm = residual_[m] + dm;
  // Capacity γ more on i → j and γ less on j → i change the cost of a cut by
  // γ (b_j − b_i), which γ more on source → i and on j → sink cancel up to
  // the constant γ: so a negative residual is lifted to zero.
  // (The sum of the two, the pair's total capacity, is ≥ 0 but may round
  // below it.)
  if (re < 0.0) {
    terminal_[i] -= re;
    terminal_[j] += re;
    rm = std::max(rm + re, 0.0);
    re = 0.0;
  } else if (rm < 0.0) {
    terminal_[j] -= rm;
    terminal_[i] += rm;
    re = std::max(re + rm, 0.0);
    rm = 0.0;
  }
  residual_[e] = re;
  residual_[m] = rm;
  mark(i);
  mark(j);
}

void MinCut::solve_again() {
  // The distance stamps count augmentations since the last solve(): well
  // before they could wrap, the trees are grown afresh from the current flow.
  if (time_ > kRestart) {
    solve();
    return;
  }
  // Every changed node is made a root of the tree its terminal capacity
  // points to, or an orphan when it has none: that covers every changed arc,
  // both of whose ends are marked. A node changing trees leaves its unmarked
  // children orphans (the marked ones take their own turn, so no orphan is
  // ever made a root before adopt() reaches it) and wakes its neighbours.
  ++time_;
  for (const std::uint32_t i : marked_) {
    Node& v = nodes_[i];
    activate(i);
    const double t = terminal_[i];
    if (!(t > 0.0 || t < 0.0)) {
      if (v.tree != kFree) make_orphan(i);
      continue;
    }
    const std::uint8_t tree = t > 0.0 ? kSourceTree : kSinkTree;
    if (v.tree != tree)
      for (std::uint32_t e = offsets_[i]; e < offsets_[i + 1]; ++e) {
        const std::uint32_t j = heads_[e];
        Node& w = nodes_[j];
        if (w.tree == kFree) continue;
        if (!w.marked && v.tree != kFree && w.tree == v.tree && w.parent == mates_[e]) make_orphan(j);
        // A passive node only has residual arcs to its own tree; i joins
        // the other one, so its neighbours look again.
        activate(j);
      }
    v.tree = tree;
    v.parent = kTerminal;
    v.stamp = time_;
    v.dist = 1;
  }
  for (const std::uint32_t i : marked_) nodes_[i].marked = 0;
  marked_.clear();
  adopt();
  run();
}

}  // namespace mrf::detail
