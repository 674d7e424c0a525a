// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/anneal.hpp>

#include <algorithm>
#include <atomic>
#include <barrier>
#include <cmath>
#include <exception>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/random.hpp>

#include "anneal_fast_path.hpp"

namespace mrf {
namespace {

using detail::BlockResult;
using detail::ConditionalSums;
using detail::CountedMetropolis;
using detail::propose;

// Sites per block: the unit of work and of energy summation. Blocks are fixed
// by the colour order alone, so the sums do not depend on the thread count.
constexpr std::size_t block_size = 2048;

// One update of every site of a block, by Metropolis or heat bath.
//
// The local energy of site s with label l, the part of U that depends on x_s
// (Energy), is
//   U_s(l) = u_s(l) − 2β Σ_t T_st [x_t = l] − 2β₂ Σ_t P_st [x_t = l],
// over the neighbours t of s, with u_s the unary row and T_st (P_st) the
// number of 3-site (2-site) cliques that hold s and t, or on a weighted graph
// the sum of their weights (NeighbourWeights). The kernels are templates on
// that relation type: integer counts keep integer sums. All random bits of an
// update come from r = random_bits(seed, sweep, s), so a site's draw does not
// depend on the order of the updates or on the thread that runs them.
class Sweep {
 public:
  Sweep(const Energy& energy, Labelling& x, const AnnealOptions& o, ConditionalSums tally)
      : energy_(energy), x_(x), o_(o), C_(static_cast<unsigned>(energy.labels())),
        two_beta_(2.0 * energy.beta()), two_beta2_(2.0 * energy.beta2()), tally_(tally) {
    // The neighbour rows in CSR form: row s is [offsets_[s], offsets_[s + 1])
    // of neighbours_ and cliques_.
    offsets_ = energy.graph().neighbour_offsets().data();
    neighbours_ = energy.graph().neighbour_sites().data();
    cliques_ = energy.graph().neighbour_cliques().data();
    weights_ = energy.graph().weighted() ? energy.graph().neighbour_weights().data() : nullptr;
  }

  // Updates sites[0, count) in sweep `sweep` at temperature 1 / inv_t. Sites
  // of one colour class share no clique, so blocks of a class may run at once.
  BlockResult run(const SiteIndex* sites, std::size_t count, int sweep, double inv_t) const {
    const std::uint64_t key = stream_key(o_.seed, static_cast<std::uint64_t>(sweep));
    double* const sums = sweep >= tally_.from ? tally_.sums : nullptr;
    if (weights_)
      return o_.update == SiteUpdate::metropolis ? metropolis(weights_, sites, count, key, inv_t)
                                                 : heat_bath(weights_, sites, count, key, inv_t, sums);
    return o_.update == SiteUpdate::metropolis ? metropolis(cliques_, sites, count, key, inv_t)
                                               : heat_bath(cliques_, sites, count, key, inv_t, sums);
  }

 private:
  // Metropolis: propose l uniformly among the C − 1 labels other than the
  // current c (from the low 32 bits of r), and accept with probability
  // min(1, e^{−Δ/T}) (from the high 32), where
  //   Δ = U_s(l) − U_s(c) = u_s(l) − u_s(c) − 2β d₃ − 2β₂ d₂,
  //   d₃ = Σ_t T_st ([x_t = l] − [x_t = c]),  d₂ likewise with P_st.
  template <class Relation>
  BlockResult metropolis(const Relation* cliques, const SiteIndex* sites, std::size_t count, std::uint64_t key,
                         double inv_t) const {
    using Sum = std::conditional_t<std::is_same_v<Relation, NeighbourWeights>, double, std::int32_t>;
    BlockResult out;
    Label* const x = x_.data();  // a local: the label stores may alias any member
    for (std::size_t i = 0; i < count; ++i) {
      const SiteIndex s = sites[i];
      const std::uint64_t r = stream_bits(key, s);
      const unsigned cur = x[s];
      const unsigned prop = propose(r, cur, C_);
      Sum d3 = 0, d2 = 0;
      for (SiteIndex e = offsets_[s]; e < offsets_[s + 1]; ++e) {
        const unsigned t = x[neighbours_[e]];
        const std::int32_t sel = std::int32_t{t == prop} - std::int32_t{t == cur};
        d3 += sel * cliques[e].triples;
        d2 += sel * cliques[e].pairs;
      }
      const double* u = energy_.unary_row(s);
      const double delta = u[prop] - u[cur] - two_beta_ * d3 - two_beta2_ * d2;
      if (static_cast<double>(r >> 32) * 0x1.0p-32 < std::exp(-(delta * inv_t))) {
        x[s] = static_cast<Label>(prop);
        out.delta += delta;
        ++out.changes;
      }
    }
    return out;
  }

  // Heat bath: draw l with probability e^{−U_s(l)/T} / Σ_m e^{−U_s(m)/T}, by
  // inverting the cumulative weights at the uniform from the high 53 bits of
  // r. The weights are taken relative to the lowest U_s, so none overflows.
  // With sums (ConditionalSums), the normalised weights are added to the site's row.
  template <class Relation>
  BlockResult heat_bath(const Relation* cliques, const SiteIndex* sites, std::size_t count, std::uint64_t key,
                        double inv_t, double* sums) const {
    using Sum = std::conditional_t<std::is_same_v<Relation, NeighbourWeights>, double, long>;
    BlockResult out;
    std::vector<double> local(C_), weight(C_);
    std::vector<Sum> agree3(C_), agree2(C_);
    for (std::size_t i = 0; i < count; ++i) {
      const SiteIndex s = sites[i];
      const std::uint64_t r = stream_bits(key, s);
      const unsigned cur = x_[s];
      std::fill(agree3.begin(), agree3.end(), 0);
      std::fill(agree2.begin(), agree2.end(), 0);
      for (SiteIndex e = offsets_[s]; e < offsets_[s + 1]; ++e) {
        const Label t = x_[neighbours_[e]];
        agree3[t] += cliques[e].triples;
        agree2[t] += cliques[e].pairs;
      }
      const double* u = energy_.unary_row(s);
      double lowest = INFINITY;
      for (unsigned l = 0; l < C_; ++l) {
        local[l] = u[l] - two_beta_ * static_cast<double>(agree3[l]) - two_beta2_ * static_cast<double>(agree2[l]);
        lowest = std::min(lowest, local[l]);
      }
      double sum = 0.0;
      for (unsigned l = 0; l < C_; ++l) sum += weight[l] = std::exp(-(local[l] - lowest) * inv_t);
      if (sums) {
        double* const row = sums + static_cast<std::size_t>(s) * C_;
        const double scale = 1.0 / sum;
        for (unsigned l = 0; l < C_; ++l) row[l] += weight[l] * scale;
      }
      double pick = unit_double(r) * sum;
      unsigned chosen = C_ - 1;
      for (unsigned l = 0; l < C_; ++l)
        if ((pick -= weight[l]) < 0.0) {
          chosen = l;
          break;
        }
      if (chosen != cur) {
        out.delta += local[chosen] - local[cur];
        x_[s] = static_cast<Label>(chosen);
        ++out.changes;
      }
    }
    return out;
  }

  const Energy& energy_;
  Labelling& x_;
  const AnnealOptions& o_;
  const unsigned C_;
  const double two_beta_, two_beta2_;
  const SiteIndex* offsets_;
  const SiteIndex* neighbours_;
  const NeighbourCliques* cliques_;
  const NeighbourWeights* weights_;  // null on an unweighted graph
  const ConditionalSums tally_;
};

}  // namespace

OptimizeResult detail::anneal(const Energy& energy, Labelling x, const AnnealOptions& o, bool fast_path,
                              ConditionalSums tally) {
  energy.check(x);
  if (!(o.t1 > 0.0) || !std::isfinite(o.t1)) throw Error("start temperature must be > 0");
  if (!(o.cooling > 0.0) || !std::isfinite(o.cooling)) throw Error("cooling factor must be > 0");
  if (o.iterations < 0) throw Error("iterations must be >= 0");
  if (o.threads < 0) throw Error("threads must be >= 0");

  const ColourClasses& order = energy.graph().colour_classes();
  // Blocks never straddle two colour classes.
  std::vector<std::pair<std::size_t, std::size_t>> blocks;  // [begin, end) into order.sites
  std::vector<std::size_t> class_blocks{0};
  for (std::size_t c = 0; c + 1 < order.begin.size(); ++c) {
    for (std::size_t b = order.begin[c]; b < order.begin[c + 1]; b += block_size)
      blocks.emplace_back(b, std::min(b + block_size, order.begin[c + 1]));
    class_blocks.push_back(blocks.size());
  }
  const std::size_t classes = class_blocks.size() - 1;
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  // A thread needs at least one block per colour class on average to pay for
  // its barrier waits; small graphs run on the caller's thread alone.
  const std::size_t blocks_per_class = classes == 0 ? 0 : blocks.size() / classes;
  const std::size_t threads = std::max<std::size_t>(
      1, std::min<std::size_t>(o.threads == 0 ? hw : static_cast<std::size_t>(o.threads), blocks_per_class));

  OptimizeResult result;
  result.trace.reserve(static_cast<std::size_t>(o.iterations));
  // long double: the running sum absorbs up to 50·n small increments.
  long double running = energy.total(x, static_cast<int>(threads));
  const Sweep generic(energy, x, o, tally);
  // Where it applies, the fast path (anneal_fast_path.hpp) runs the
  // Metropolis updates instead: the same results from fewer reads.
  std::optional<CountedMetropolis> counted;
  if (fast_path && energy.labels() > 1 && CountedMetropolis::applies(energy, o))
    counted.emplace(energy, x, o, threads > 1);
  std::vector<BlockResult> block_results(blocks.size());
  const bool update = energy.labels() > 1;

  // Each class's blocks are cut into as many ranges as threads; thread t
  // (the caller is 0) claims blocks one at a time from range t, then from the
  // others' ranges, and waits at the barrier before the next class. The
  // classes are ordered by stretches of site indices (ColourClasses), so a
  // thread's own range covers the same sites in every class and their labels
  // stay in its cache; claiming, rather than a fixed share, keeps every
  // thread busy when one is slowed. Which thread runs a block does not change
  // the result.
  int sweep = 0;
  double inv_t = 0.0;
  bool stop = false;
  struct alignas(64) Cursor {  // a cache line each: every thread updates its own
    std::atomic<std::size_t> next{0};
  };
  std::vector<Cursor> cursor(classes * threads);
  auto range_begin = [&](std::size_t c, std::size_t r) {
    return class_blocks[c] + (class_blocks[c + 1] - class_blocks[c]) * r / threads;
  };
  auto run_class = [&](std::size_t c, std::size_t t) {
    for (std::size_t k = 0; k < threads; ++k) {
      const std::size_t r = (t + k) % threads, first = range_begin(c, r), end = range_begin(c, r + 1);
      for (;;) {
        const std::size_t b = first + cursor[c * threads + r].next.fetch_add(1, std::memory_order_relaxed);
        if (b >= end) break;
        const SiteIndex* sites = order.sites.data() + blocks[b].first;
        const std::size_t count = blocks[b].second - blocks[b].first;
        block_results[b] = counted ? counted->run(sites, blocks[b].first, count, sweep, inv_t)
                                   : generic.run(sites, count, sweep, inv_t);
      }
    }
  };
  std::barrier sync(static_cast<std::ptrdiff_t>(threads));
  auto work = [&](std::size_t t) {
    for (;;) {
      sync.arrive_and_wait();  // sweep start (parameters set by thread 0)
      if (stop) return;
      for (std::size_t c = 0; c < classes; ++c) {
        run_class(c, t);
        sync.arrive_and_wait();
      }
    }
  };
  std::vector<std::jthread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work, t);

  double temperature = o.t1;
  std::exception_ptr error;
  for (int i = 1; i <= o.iterations; ++i, temperature *= o.cooling) {
    sweep = i;
    inv_t = 1.0 / temperature;
    std::size_t changes = 0;
    if (update) {
      for (Cursor& k : cursor) k.next.store(0, std::memory_order_relaxed);  // published by the barrier
      sync.arrive_and_wait();
      for (std::size_t c = 0; c < classes; ++c) {
        run_class(c, 0);
        sync.arrive_and_wait();
      }
      for (const BlockResult& br : block_results) running += br.delta, changes += br.changes;
    }
    result.trace.push_back(static_cast<double>(running));
    result.sweeps = i;
    bool go = true;
    // An exception of the callback (a caller's interruption) is rethrown once
    // the workers are released: they wait at the barrier for the next sweep.
    try {
      go = !o.on_sweep || o.on_sweep(SweepInfo{i, o.iterations, temperature, static_cast<double>(running), changes, &x});
    } catch (...) {
      error = std::current_exception();
      go = false;
    }
    if (!go) {
      result.stopped = true;
      break;
    }
  }
  stop = true;
  sync.arrive_and_wait();  // releases the workers, which see stop and return
  pool.clear();
  if (error) std::rethrow_exception(error);
  result.energy = energy.total(x, static_cast<int>(threads));
  result.labels = std::move(x);
  return result;
}

OptimizeResult anneal(const Energy& energy, Labelling labels, const AnnealOptions& options) {
  return detail::anneal(energy, std::move(labels), options, true);
}

}  // namespace mrf
