// SPDX-License-Identifier: GPL-3.0-or-later
// The minimum cut against enumeration of every cut (tiny networks) and
// against shortest augmenting paths (larger ones), with integer capacities so
// that every comparison is exact.

#include "min_cut.hpp"

#include <algorithm>
#include <cstdint>
#include <deque>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <mrf/random.hpp>

using mrf::detail::MinCut;

namespace {

// A symmetric network in compressed rows, sorted by neighbour, with random
// integer capacities in [0, max_capacity] each way and terminal capacities in
// [−max_terminal, max_terminal].
struct Network {
  std::size_t n = 0;
  std::vector<std::uint32_t> offsets, heads, mates;
  std::vector<double> capacity, terminal;
};

Network random_network(std::uint64_t seed, std::size_t n, std::size_t edges, int max_capacity, int max_terminal) {
  mrf::SplitMix64 rng(seed);
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::size_t k = 0; k < edges && n > 1; ++k) {
    const auto i = static_cast<std::uint32_t>(rng.next() % n), j = static_cast<std::uint32_t>(rng.next() % n);
    if (i != j) pairs.insert({std::min(i, j), std::max(i, j)});
  }
  std::vector<std::vector<std::uint32_t>> rows(n);
  for (const auto& [i, j] : pairs) rows[i].push_back(j), rows[j].push_back(i);
  Network net;
  net.n = n;
  net.offsets.push_back(0);
  for (auto& row : rows) {
    std::sort(row.begin(), row.end());
    net.heads.insert(net.heads.end(), row.begin(), row.end());
    net.offsets.push_back(static_cast<std::uint32_t>(net.heads.size()));
  }
  net.mates.resize(net.heads.size());
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t e = net.offsets[i]; e < net.offsets[i + 1]; ++e) {
      const std::uint32_t j = net.heads[e];
      const auto f = std::lower_bound(net.heads.begin() + net.offsets[j], net.heads.begin() + net.offsets[j + 1], i);
      net.mates[e] = static_cast<std::uint32_t>(f - net.heads.begin());
    }
  for (std::size_t e = 0; e < net.heads.size(); ++e)
    net.capacity.push_back(static_cast<double>(rng.next() % static_cast<std::uint64_t>(max_capacity + 1)));
  for (std::size_t i = 0; i < n; ++i)
    net.terminal.push_back(static_cast<double>(static_cast<int>(rng.next() % (2 * max_terminal + 1)) - max_terminal));
  return net;
}

// The sink side of `cut`'s last solve.
std::vector<bool> sink_side_of(const MinCut& cut, std::size_t n) {
  std::vector<bool> sink(n);
  for (std::size_t i = 0; i < n; ++i) sink[i] = cut.sink_side(i);
  return sink;
}

// The cut's sink side by MinCut, on a fresh object or on `cut`.
std::vector<bool> sink_side(const Network& net, MinCut& cut) {
  std::copy(net.capacity.begin(), net.capacity.end(), cut.residual());
  std::copy(net.terminal.begin(), net.terminal.end(), cut.terminal());
  cut.solve();
  return sink_side_of(cut, net.n);
}

std::vector<bool> sink_side(const Network& net) {
  MinCut cut(net.n, net.offsets.data(), net.heads.data(), net.mates.data());
  return sink_side(net, cut);
}

double cut_cost(const Network& net, const std::vector<bool>& sink) {
  double cost = 0.0;
  for (std::size_t i = 0; i < net.n; ++i) {
    cost += sink[i] ? std::max(net.terminal[i], 0.0) : std::max(-net.terminal[i], 0.0);
    for (std::uint32_t e = net.offsets[i]; e < net.offsets[i + 1]; ++e)
      if (!sink[i] && sink[net.heads[e]]) cost += net.capacity[e];
  }
  return cost;
}

// The union of all minimum cuts' sink sides (minimum cuts are closed under
// union), by enumeration.
std::vector<bool> enumerated_sink_side(const Network& net) {
  double best = std::numeric_limits<double>::infinity();
  std::vector<bool> largest(net.n, false);
  for (std::uint32_t mask = 0; mask < (1u << net.n); ++mask) {
    std::vector<bool> sink(net.n);
    for (std::size_t i = 0; i < net.n; ++i) sink[i] = (mask >> i) & 1u;
    const double cost = cut_cost(net, sink);
    if (cost < best) best = cost, largest.assign(net.n, false);
    if (cost == best)
      for (std::size_t i = 0; i < net.n; ++i) largest[i] = largest[i] || sink[i];
  }
  return largest;
}

// Shortest augmenting paths (Edmonds–Karp) from a super-source: the sink side is what the source cannot reach at the end.
std::vector<bool> augmenting_paths_sink_side(const Network& net) {
  std::vector<double> residual = net.capacity, source(net.n), sink(net.n);
  for (std::size_t i = 0; i < net.n; ++i) {
    source[i] = std::max(net.terminal[i], 0.0);
    sink[i] = std::max(-net.terminal[i], 0.0);
  }
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  for (;;) {
    // Breadth first from every node with residual source capacity.
    std::vector<std::uint32_t> via(net.n, none);  // the entry the node was reached by
    std::vector<bool> seen(net.n, false);
    std::deque<std::uint32_t> queue;
    for (std::uint32_t i = 0; i < net.n; ++i)
      if (source[i] > 0.0) seen[i] = true, queue.push_back(i);
    std::uint32_t end = none;
    while (!queue.empty() && end == none) {
      const std::uint32_t i = queue.front();
      queue.pop_front();
      if (sink[i] > 0.0) {
        end = i;
        break;
      }
      for (std::uint32_t e = net.offsets[i]; e < net.offsets[i + 1]; ++e)
        if (residual[e] > 0.0 && !seen[net.heads[e]]) {
          seen[net.heads[e]] = true;
          via[net.heads[e]] = e;
          queue.push_back(net.heads[e]);
        }
    }
    if (end == none) {
      std::vector<bool> outside(net.n);
      for (std::size_t i = 0; i < net.n; ++i) outside[i] = !seen[i];
      return outside;
    }
    double flow = sink[end];
    std::uint32_t i = end;
    for (; via[i] != none; i = net.heads[net.mates[via[i]]]) flow = std::min(flow, residual[via[i]]);
    flow = std::min(flow, source[i]);
    sink[end] -= flow;
    for (i = end; via[i] != none; i = net.heads[net.mates[via[i]]]) {
      residual[via[i]] -= flow;
      residual[net.mates[via[i]]] += flow;
    }
    source[i] -= flow;
  }
}

TEST(MinCut, LargestMinimumCutOfTinyNetworksByEnumeration) {
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    const std::size_t n = 1 + seed % 11;
    // Small integer capacities make ties between cuts common.
    const Network net = random_network(seed, n, 2 * n, 3, 4);
    const std::vector<bool> expected = enumerated_sink_side(net);
    ASSERT_EQ(sink_side(net), expected) << "seed " << seed;
  }
}

TEST(MinCut, AgreesWithShortestAugmentingPathsOnLargerNetworks) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const std::size_t n = 200 + 97 * seed;
    const Network net = random_network(seed * 7919, n, 3 * n, 20, 25);
    const std::vector<bool> cut = sink_side(net);
    ASSERT_EQ(cut, augmenting_paths_sink_side(net)) << "seed " << seed;
    EXPECT_GT(std::count(cut.begin(), cut.end(), true), 0);
    EXPECT_LT(std::count(cut.begin(), cut.end(), true), static_cast<long>(n));
  }
}

TEST(MinCut, SolvesAgainFromScratchWithNewCapacities) {
  Network net = random_network(5, 300, 900, 10, 12);
  MinCut cut(net.n, net.offsets.data(), net.heads.data(), net.mates.data());
  for (std::uint64_t round = 0; round < 5; ++round) {
    // Same shape, new capacities.
    mrf::SplitMix64 rng(round);
    for (double& c : net.capacity) c = static_cast<double>(rng.next() % 11);
    for (double& t : net.terminal) t = static_cast<double>(static_cast<int>(rng.next() % 25) - 12);
    ASSERT_EQ(sink_side(net, cut), augmenting_paths_sink_side(net)) << "round " << round;
  }
}

TEST(MinCut, EmptyAndArcFreeNetworks) {
  const std::vector<std::uint32_t> offsets{0, 0, 0, 0};
  MinCut none(0, offsets.data(), nullptr, nullptr);
  none.solve();
  MinCut isolated(3, offsets.data(), nullptr, nullptr);
  isolated.terminal()[0] = 2.0;   // source side
  isolated.terminal()[1] = -1.0;  // sink side
  isolated.terminal()[2] = 0.0;   // free: sink side
  isolated.solve();
  EXPECT_FALSE(isolated.sink_side(0));
  EXPECT_TRUE(isolated.sink_side(1));
  EXPECT_TRUE(isolated.sink_side(2));
}

}  // namespace

namespace {

// Random changes to some arcs and terminals, applied to `net` and to `cut`
// (already solved for net).
void change_randomly(Network& net, MinCut& cut, std::uint64_t seed, std::size_t changes) {
  mrf::SplitMix64 rng(seed);
  for (std::size_t k = 0; k < changes; ++k) {
    if (rng.next() % 2 == 0 && !net.heads.empty()) {
      const auto e = static_cast<std::uint32_t>(rng.next() % net.heads.size()), m = net.mates[e];
      const double ce = static_cast<double>(rng.next() % 11), cm = static_cast<double>(rng.next() % 11);
      cut.change_arc(e, ce - net.capacity[e], cm - net.capacity[m]);
      net.capacity[e] = ce;
      net.capacity[m] = cm;
    } else {
      const auto i = static_cast<std::uint32_t>(rng.next() % net.n);
      const double t = static_cast<double>(static_cast<int>(rng.next() % 25) - 12);
      cut.change_terminal(i, t - net.terminal[i]);
      net.terminal[i] = t;
    }
  }
}

TEST(MinCut, SolvedAgainAfterChangesAgreesWithAFreshSolve) {
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const std::size_t n = 2 + seed % 10;
    Network net = random_network(seed, n, 2 * n, 3, 4);
    MinCut cut(net.n, net.offsets.data(), net.heads.data(), net.mates.data());
    sink_side(net, cut);
    for (std::uint64_t round = 0; round < 4; ++round) {
      change_randomly(net, cut, seed * 10 + round, 1 + round);
      cut.solve_again();
      ASSERT_EQ(sink_side_of(cut, net.n), enumerated_sink_side(net)) << "seed " << seed << " round " << round;
    }
  }
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Network net = random_network(seed * 31, 2000, 6000, 10, 12);
    MinCut cut(net.n, net.offsets.data(), net.heads.data(), net.mates.data());
    sink_side(net, cut);
    for (std::uint64_t round = 0; round < 5; ++round) {
      change_randomly(net, cut, seed * 100 + round, 5 + 40 * round);
      // Solving from scratch on the changed residual network (what
      // solve_again falls back to when its stamps grow old) cuts alike.
      if (round == 3)
        cut.solve();
      else
        cut.solve_again();
      ASSERT_EQ(sink_side_of(cut, net.n), augmenting_paths_sink_side(net)) << "seed " << seed << " round " << round;
    }
  }
}

}  // namespace

namespace {

// The cut solved by ranges of part_nodes nodes on `threads` threads.
std::vector<bool> sink_side_by_parts(const Network& net, MinCut& cut, int threads, std::size_t part_nodes) {
  std::copy(net.capacity.begin(), net.capacity.end(), cut.residual());
  std::copy(net.terminal.begin(), net.terminal.end(), cut.terminal());
  cut.solve(threads, part_nodes);
  return sink_side_of(cut, net.n);
}

TEST(MinCut, SolvedByPartsCutsAsEnumerationOnTinyNetworks) {
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const std::size_t n = 2 + seed % 10;
    const Network net = random_network(seed, n, 2 * n, 3, 4);
    const std::vector<bool> expected = enumerated_sink_side(net);
    for (const std::size_t part_nodes : {1, 2, 3}) {
      MinCut cut(net.n, net.offsets.data(), net.heads.data(), net.mates.data());
      ASSERT_EQ(sink_side_by_parts(net, cut, 1 + static_cast<int>(seed % 3), part_nodes), expected)
          << "seed " << seed << " parts of " << part_nodes;
    }
  }
}

TEST(MinCut, SolvedByPartsGivesOneFlowForAnyThreadCountAndSolvesAgain) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Network net = random_network(seed * 131, 3000, 9000, 10, 12);
    const std::vector<bool> expected = augmenting_paths_sink_side(net);
    std::vector<double> first_residual, first_terminal;
    for (const int threads : {1, 2, 3}) {
      MinCut cut(net.n, net.offsets.data(), net.heads.data(), net.mates.data());
      ASSERT_EQ(sink_side_by_parts(net, cut, threads, 100 + 50 * seed), expected) << "seed " << seed;
      const std::vector<double> residual(cut.residual(), cut.residual() + net.heads.size());
      const std::vector<double> terminal(cut.terminal(), cut.terminal() + net.n);
      if (threads == 1) {
        first_residual = residual;
        first_terminal = terminal;
      } else {
        EXPECT_EQ(residual, first_residual) << "seed " << seed << ", " << threads << " threads";
        EXPECT_EQ(terminal, first_terminal) << "seed " << seed << ", " << threads << " threads";
      }
    }
    // Dynamic solves continue from a flow pushed by parts.
    Network changed = net;
    MinCut cut(changed.n, changed.offsets.data(), changed.heads.data(), changed.mates.data());
    sink_side_by_parts(changed, cut, 2, 500);
    for (std::uint64_t round = 0; round < 3; ++round) {
      change_randomly(changed, cut, seed * 100 + round, 20 + 40 * round);
      cut.solve_again();
      ASSERT_EQ(sink_side_of(cut, changed.n), augmenting_paths_sink_side(changed))
          << "seed " << seed << " round " << round;
    }
  }
}

// A w × h grid of 8-neighbour arcs in row-major order (neighbours close in
// index, as in a breadth-first numbering), with real capacities in [0, 10)
// (a fifth of them 0) and terminal capacities in [−12, 12).
Network grid_network(std::uint64_t seed, std::uint32_t w, std::uint32_t h) {
  mrf::SplitMix64 rng(seed);
  Network net;
  net.n = std::size_t{w} * h;
  net.offsets.push_back(0);
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x) {
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto nx = static_cast<std::int64_t>(x) + dx, ny = static_cast<std::int64_t>(y) + dy;
          if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          net.heads.push_back(static_cast<std::uint32_t>(ny * w + nx));  // ascending: rows sorted
        }
      net.offsets.push_back(static_cast<std::uint32_t>(net.heads.size()));
    }
  net.mates.resize(net.heads.size());
  for (std::uint32_t i = 0; i < net.n; ++i)
    for (std::uint32_t e = net.offsets[i]; e < net.offsets[i + 1]; ++e) {
      const std::uint32_t j = net.heads[e];
      const auto f = std::lower_bound(net.heads.begin() + net.offsets[j], net.heads.begin() + net.offsets[j + 1], i);
      net.mates[e] = static_cast<std::uint32_t>(f - net.heads.begin());
    }
  for (std::size_t e = 0; e < net.heads.size(); ++e)
    net.capacity.push_back(rng.uniform() < 0.2 ? 0.0 : 10.0 * rng.uniform());
  for (std::size_t i = 0; i < net.n; ++i) net.terminal.push_back(24.0 * rng.uniform() - 12.0);
  return net;
}

TEST(MinCut, SolvedByPartsOnAGridCutsAsAWholeSolveAndSolvesAgain) {
  // Real capacities: the flows of the two ways round differently, and the
  // cuts agree where no two cut costs tie (with random reals, none do).
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Network net = grid_network(seed, 90, 70);
    const std::vector<bool> whole = sink_side(net);
    std::vector<double> first_residual;
    for (const int threads : {1, 2, 3}) {
      MinCut cut(net.n, net.offsets.data(), net.heads.data(), net.mates.data());
      ASSERT_EQ(sink_side_by_parts(net, cut, threads, 1000 + 300 * seed), whole) << "seed " << seed;
      const std::vector<double> residual(cut.residual(), cut.residual() + net.heads.size());
      if (threads == 1)
        first_residual = residual;
      else
        EXPECT_EQ(residual, first_residual) << "seed " << seed << ", " << threads << " threads";
    }
    // Changes across the ranges' borders too, solved again from the flow of
    // the parts and compared with a whole solve of the changed network.
    MinCut cut(net.n, net.offsets.data(), net.heads.data(), net.mates.data());
    sink_side_by_parts(net, cut, 2, 1500);
    for (std::uint64_t round = 0; round < 3; ++round) {
      mrf::SplitMix64 rng(seed * 10 + round);
      for (int k = 0; k < 300; ++k) {
        const auto i = static_cast<std::uint32_t>(1400 + rng.next() % 400);  // about the first border
        const std::uint32_t e = net.offsets[i] + static_cast<std::uint32_t>(rng.next() % (net.offsets[i + 1] - net.offsets[i]));
        const double ce = 10.0 * rng.uniform(), cm = 10.0 * rng.uniform();
        cut.change_arc(e, ce - net.capacity[e], cm - net.capacity[net.mates[e]]);
        net.capacity[e] = ce;
        net.capacity[net.mates[e]] = cm;
        const double t = 24.0 * rng.uniform() - 12.0;
        cut.change_terminal(i, t - net.terminal[i]);
        net.terminal[i] = t;
      }
      cut.solve_again();
      ASSERT_EQ(sink_side_of(cut, net.n), sink_side(net)) << "seed " << seed << " round " << round;
    }
  }
}

}  // namespace
