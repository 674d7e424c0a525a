// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/anneal.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <thread>

#include <mrf/detail/parallel.hpp>
#include <mrf/error.hpp>
#include <mrf/random.hpp>


namespace mrf {
namespace {

// Sites per block: the unit of work and of energy summation (fixed, so sums
// do not depend on the thread count).
constexpr std::size_t block_size = 2048;

struct BlockResult {
  double delta = 0.0;
  std::size_t changes = 0;
};

// Bounds of −ln(u) over buckets of uniforms u = k·2^−32 (k a 32-bit
// integer), bucketed by the top bucket_bits bits of k: for u in
// [b/B, (b+1)/B), −ln(u) lies in (−ln((b+1)/B), −ln(b/B)]. The bounds are
// widened by 1e-9 so that z < lo ⇒ std::exp(−z) > u and z ≥ hi ⇒
// std::exp(−z) ≤ u hold despite the rounding of log and exp.
struct AcceptTable {
  static constexpr int bucket_bits = 10;
  static constexpr std::size_t buckets = std::size_t{1} << bucket_bits;
  double lo[buckets];
  double hi[buckets];
};

const AcceptTable& accept_table() {
  static const AcceptTable table = [] {
    AcceptTable t{};
    const double B = static_cast<double>(AcceptTable::buckets);
    for (std::size_t b = 0; b < AcceptTable::buckets; ++b) {
      t.lo[b] = -std::log(static_cast<double>(b + 1) / B) - 1e-9;
      t.hi[b] = b == 0 ? INFINITY : -std::log(static_cast<double>(b) / B) + 1e-9;
    }
    return t;
  }();
  return table;
}

// Downhill always, uphill with probability e^{−Δ/T}: accept when
// uniform < e^{−z}, z = Δ/T, i.e. when z < −ln(uniform). The high 32 bits of
// r give the uniform (the low 32 chose the label); its top bits pick a bucket
// of uniforms whose −ln lies in [lo, hi), so only a z inside that interval
// (about one proposal in a thousand) needs std::exp. The decisions are
// exactly those of `uniform < std::exp(−z)`, without a data-dependent branch
// in the common case. (A downhill move, z ≤ 0 < lo, is accepted by the first
// test, except in the top bucket, where std::exp(−z) ≥ 1 > uniform decides it.)
[[gnu::always_inline]] inline bool accepts(const AcceptTable& table, std::uint64_t r, double z) {
  const std::uint64_t bits = r >> 32;
  const std::size_t bucket = static_cast<std::size_t>(bits >> (32 - AcceptTable::bucket_bits));
  const double lo = table.lo[bucket], hi = table.hi[bucket];
  bool accept = z < lo;
  if ((z >= lo) & (z < hi)) [[unlikely]]
    accept = static_cast<double>(bits) * 0x1.0p-32 < std::exp(-z);
  return accept;
}

// The proposed label: uniform among the C − 1 others, from the low 32 bits of
// r. N = 2 (C fixed at 2): the other label, as below(r, 1) = 0 gives.
template <unsigned N>
[[gnu::always_inline]] inline unsigned proposal(std::uint64_t r, unsigned cur, unsigned C) {
  if constexpr (N == 2) return cur ^ 1u;
  const unsigned prop = cur + 1 + below(r, C - 1);  // < 2C: a subtraction, not a division
  return prop >= C ? prop - C : prop;
}

// Field l of a word of W-bit fields.
template <unsigned W, class Word>
[[gnu::always_inline]] inline std::int32_t field(Word a, unsigned l) {
  return static_cast<std::int32_t>((a >> (l * W)) & ((Word{1} << W) - 1));
}

// A barrier for the colour-class phases, which last only tens of
// microseconds on meshes of some ten thousand sites: waiting threads spin
// briefly (a futex sleep and wake-up costs about as much as a phase) and then
// sleep, so that a machine with more threads than free cores still progresses.
class PhaseBarrier {
 public:
  explicit PhaseBarrier(std::size_t threads) : threads_(threads) {}

  void arrive_and_wait() {
    const std::uint32_t generation = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads_) {
      arrived_.store(0, std::memory_order_relaxed);
      generation_.fetch_add(1, std::memory_order_release);
      generation_.notify_all();
      return;
    }
    for (int i = 0; i < spin_limit; ++i) {
      if (generation_.load(std::memory_order_acquire) != generation) return;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    }
    while (generation_.load(std::memory_order_acquire) == generation)
      generation_.wait(generation, std::memory_order_acquire);
  }

 private:
  static constexpr int spin_limit = 4000;
  const std::size_t threads_;
  std::atomic<std::size_t> arrived_{0};
  std::atomic<std::uint32_t> generation_{0};
};

// Which clique kinds the graph has: the Metropolis loop skips the counts of
// an absent kind (a mesh has triangles only). counted: 3-site cliques only,
// with a packed count word per site that fits (counted_bits), kept up to
// date as labels change, so that a sweep reads no neighbour at all (see
// Sweeper::counted). unit_pairs: 2-site cliques only, each neighbour in
// exactly one (face sites), so the loop needs no multiplicities.
enum class Kinds { triples, counted, pairs, unit_pairs, both };

// The width of the fields, one per label, in which the comparing loop adds a
// site's clique counts within one 64-bit word: 16 bits for C ≤ 4, 8 for
// C ≤ 8, when every site's counts summed over its neighbours fit (a mesh
// vertex of degree d sums 2d); 0 (compare each neighbour's label) otherwise.
// A graph of 3-site cliques only gets 0 whenever its count words do not fit
// (counted_bits), so only the kinds with 2-site cliques use the fields.
unsigned field_bits(const SiteGraph& graph, int C) {
  const std::uint64_t largest = std::max(graph.max_clique_sums().triples, graph.max_clique_sums().pairs);
  if (C <= 4 && largest <= 0xffff) return 16;
  if (C <= 8 && largest <= 0xff) return 8;
  return 0;
}

// The field width of the count words of the counted kernel: the narrowest of
// 8 and 16 bits in which every site's 3-site clique counts sum, C fields
// within 64 bits; 0 when none fits (C > 8; C > 4 and a site whose counts sum
// past 255, as a closed mesh's vertex of degree 128 does; a hub of over 32767
// triangles).
unsigned counted_bits(const SiteGraph& graph, int C) {
  const std::uint64_t largest = graph.max_clique_sums().triples;
  if (C <= 8 && largest <= 0xff) return 8;
  if (C <= 4 && largest <= 0xffff) return 16;
  return 0;
}

class Sweeper {
 public:
  // threads: the threads that will run blocks at once (the counted kernel's
  // updates of other sites' words are then atomic).
  Sweeper(const Energy& energy, Labelling& x, const AnnealOptions& o, std::size_t threads)
      : energy_(energy), x_(x), o_(o), C_(energy.labels()),
        two_beta_(2.0 * energy.beta()), two_beta2_(2.0 * energy.beta2()),
        // The site graph's CSR arrays: the inner loop then runs on three
        // pointers the compiler keeps in registers.
        rowstart_(energy.graph().neighbour_offsets().data()), column_(energy.graph().neighbour_sites().data()),
        cliques_(energy.graph().neighbour_cliques().data()),
        counted_bits_(o.update == SiteUpdate::metropolis ? counted_bits(energy.graph(), C_) : 0),
        kinds_(kinds_of(energy.graph(), cliques_, counted_bits_)),
        field_bits_(field_bits(energy.graph(), C_)),
        shared_(threads > 1),
        unary_(o.update == SiteUpdate::metropolis ? ordered_unary(energy, o.threads) : std::vector<double>()) {
    if (kinds_ != Kinds::counted) return;
    if (C_ * counted_bits_ <= 32)
      init_counts(words32_);
    else
      init_counts(words64_);
  }

  // Updates sites[0, count), positions first.. of the colour order, at
  // temperature 1 / inv_t in sweep `sweep`.
  BlockResult run(const SiteIndex* sites, std::size_t first, std::size_t count, int sweep, double inv_t) const {
    if (o_.update == SiteUpdate::heat_bath) return heat_bath(sites, count, sweep, inv_t);
    switch (kinds_) {
      case Kinds::triples:  // the count words do not fit, nor then the fields (field_bits)
        return metropolis<Kinds::triples, 0, 0>(sites, first, count, sweep, inv_t);
      case Kinds::counted:
        if (!words64_.empty())
          return counted_bits_ == 16 ? counted<0, 16>(words64_.data(), sites, first, count, sweep, inv_t)
                                     : counted<0, 8>(words64_.data(), sites, first, count, sweep, inv_t);
        if (counted_bits_ == 16) return counted<2, 16>(words32_.data(), sites, first, count, sweep, inv_t);
        return C_ == 2   ? counted<2, 8>(words32_.data(), sites, first, count, sweep, inv_t)
               : C_ == 3 ? counted<3, 8>(words32_.data(), sites, first, count, sweep, inv_t)
                         : counted<0, 8>(words32_.data(), sites, first, count, sweep, inv_t);
      case Kinds::pairs:
        return dispatch<Kinds::pairs>(sites, first, count, sweep, inv_t);
      case Kinds::unit_pairs:
        return dispatch<Kinds::unit_pairs>(sites, first, count, sweep, inv_t);
      default:
        return dispatch<Kinds::both>(sites, first, count, sweep, inv_t);
    }
  }

 private:
  template <Kinds K>
  BlockResult dispatch(const SiteIndex* sites, std::size_t first, std::size_t count, int sweep, double inv_t) const {
    if (field_bits_ == 16)
      return C_ == 2   ? metropolis<K, 2, 16>(sites, first, count, sweep, inv_t)
             : C_ == 3 ? metropolis<K, 3, 16>(sites, first, count, sweep, inv_t)
                       : metropolis<K, 0, 16>(sites, first, count, sweep, inv_t);
    if (field_bits_ == 8) return metropolis<K, 0, 8>(sites, first, count, sweep, inv_t);
    return metropolis<K, 0, 0>(sites, first, count, sweep, inv_t);
  }

  // Energy's unary table in colour order (n·C doubles more): a sweep then
  // reads it front to back instead of fetching each cache line once per
  // colour class with sites in it. At a million sites, C = 3, annealing
  // 0.55 → 0.47 s on one thread, 0.31 → 0.27 s on two.
  static std::vector<double> ordered_unary(const Energy& energy, int threads) {
    const std::vector<SiteIndex>& sites = energy.graph().colour_classes().sites;
    const std::size_t C = static_cast<std::size_t>(energy.labels());
    std::vector<double> out(sites.size() * C);
    detail::for_chunks(sites.size(), std::size_t{1} << 15, detail::worker_count(threads, sites.size()),
                       [&](std::size_t begin, std::size_t end, std::size_t, std::size_t) {
                         for (std::size_t p = begin; p < end; ++p)
                           std::copy_n(energy.unary_row(sites[p]), C, out.data() + p * C);
                       });
    return out;
  }

  static Kinds kinds_of(const SiteGraph& graph, const NeighbourCliques* cliques, unsigned counted_bits) {
    if (graph.pairs().empty()) return counted_bits != 0 ? Kinds::counted : Kinds::triples;
    if (!graph.triples().empty()) return Kinds::both;
    const std::size_t edges = graph.neighbour_cliques().size();
    for (std::size_t e = 0; e < edges; ++e)
      if (cliques[e].pairs != 1) return Kinds::pairs;
    return Kinds::unit_pairs;
  }

  // N: the number of labels when fixed at compile time (2: the proposal is
  // always the other label; 3: constants the compiler folds, which frees
  // registers in the loop), 0 when read at run time. W: the field width of
  // the packed counts (see field_bits), 0 for the comparing loop.
  template <Kinds K, unsigned N, unsigned W>
  BlockResult metropolis(const SiteIndex* sites, std::size_t first, std::size_t count, int sweep, double inv_t) const {
    // Everything the loop reads lives in locals: the label stores are char
    // stores, which may alias any member, so the compiler would reload them.
    Label* const x = x_.data();
    const SiteIndex* const rowstart = rowstart_;
    const SiteIndex* const column = column_;
    const NeighbourCliques* const cliques = cliques_;
    const double two_beta = two_beta_, two_beta2 = two_beta2_;
    const unsigned C = N != 0 ? N : static_cast<unsigned>(C_);
    constexpr bool has_triples = K == Kinds::triples || K == Kinds::both;
    constexpr bool has_pairs = K == Kinds::pairs || K == Kinds::unit_pairs || K == Kinds::both;
    const std::uint64_t key = stream_key(o_.seed, static_cast<std::uint64_t>(sweep));
    const AcceptTable& table = accept_table();
    const double* const unary = unary_.data() + first * C;  // the block's rows of the ordered table
    double delta_sum = 0.0;
    std::size_t changes = 0;
    for (std::size_t i = 0; i < count; ++i) {
      const SiteIndex s = sites[i];
      const std::uint64_t r = stream_bits(key, s);
      const unsigned cur = x[s];
      const unsigned prop = proposal<N>(r, cur, C);
      // Σ_t n_st ([x_t = prop] − [x_t = cur]), for both clique counts n.
      std::int32_t d3 = 0, d2 = 0;
      if constexpr (W != 0) {
        // Σ_t n_st·2^(W·x_t): the count of every label in a W-bit field of
        // one word (field_bits), two operations per neighbour fewer than the
        // comparisons below, in the loop that dominates the sweep.
        constexpr unsigned log2_w = W == 16 ? 4 : 3;
        std::uint64_t a3 = 0, a2 = 0;
        for (SiteIndex e = rowstart[s], end = rowstart[s + 1]; e < end; ++e) {
          const unsigned shift = unsigned{x[column[e]]} << log2_w;
          if constexpr (K == Kinds::triples || K == Kinds::both) a3 += std::uint64_t{cliques[e].triples} << shift;
          if constexpr (K == Kinds::pairs || K == Kinds::both) a2 += std::uint64_t{cliques[e].pairs} << shift;
          if constexpr (K == Kinds::unit_pairs) a2 += std::uint64_t{1} << shift;
        }
        if constexpr (has_triples) d3 = field<W>(a3, prop) - field<W>(a3, cur);
        if constexpr (has_pairs) d2 = field<W>(a2, prop) - field<W>(a2, cur);
      } else {
        for (SiteIndex e = rowstart[s], end = rowstart[s + 1]; e < end; ++e) {
          const unsigned t = x[column[e]];
          const std::int32_t sel = std::int32_t{t == prop} - std::int32_t{t == cur};
          if constexpr (K == Kinds::triples || K == Kinds::both) d3 += sel * cliques[e].triples;
          if constexpr (K == Kinds::pairs || K == Kinds::both) d2 += sel * cliques[e].pairs;
          if constexpr (K == Kinds::unit_pairs) d2 += sel;
        }
      }
      const double* u = unary + i * C;
      double delta = u[prop] - u[cur];
      if constexpr (has_triples) delta -= two_beta * static_cast<double>(d3);
      if constexpr (has_pairs) delta -= two_beta2 * static_cast<double>(d2);
      const bool accept = accepts(table, r, delta * inv_t);
      x[s] = static_cast<Label>(accept ? prop : cur);
      delta_sum += accept ? delta : 0.0;
      changes += accept;
    }
    return BlockResult{delta_sum, changes};
  }

  // The kernel of the counted kind. Every position p of the colour order has
  // a word of C fields of W bits, field l holding Σ_t n_st [x_t = l] over the
  // neighbours t of its site s (n: their 3-site clique count). A site's local
  // difference is read from its own word, so the sweep reads no neighbour (the
  // words, the labels and the unary table are read front to back in colour
  // order); an accepted change adds
  // n·(2^(W·prop) − 2^(W·cur)) to each neighbour's word (modulo 2^bits, which
  // leaves every field exact: the true sums fit). Few proposals are accepted
  // (about 0.3 % at a million sites, 14 % on Lion Head), so this does much
  // less work than gathering every neighbour's label: at a million sites,
  // C = 3, the annealing stage 0.44 → 0.26 s on one thread, 0.22 → 0.15 s on
  // two (calm runs); Table 1's Lion Head 4.4 → 3.4 ms. It costs 9 bytes per
  // site for C ≤ 4 (the word, the label and the site's position). The words hold exact
  // integers, so they, and the decisions, are those of the comparing loop,
  // for any order of the updates. A neighbour is never in the site's colour
  // class, so no word is read while another thread may add to it; two sites
  // of a class may share a neighbour, so the adds are atomic on two threads
  // or more.
  template <unsigned N, unsigned W, class Word>
  BlockResult counted(Word* const words, const SiteIndex* sites, std::size_t first, std::size_t count, int sweep,
                      double inv_t) const {
    Label* const x = x_.data();
    Label* const xp = ordered_labels_.data();  // labels by position
    const SiteIndex* const rowstart = rowstart_;
    const SiteIndex* const column = column_;
    const NeighbourCliques* const cliques = cliques_;
    const SiteIndex* const position = position_.data();
    const bool shared = shared_;
    const double two_beta = two_beta_;
    const unsigned C = N != 0 ? N : static_cast<unsigned>(C_);
    const std::uint64_t key = stream_key(o_.seed, static_cast<std::uint64_t>(sweep));
    const AcceptTable& table = accept_table();
    const double* const unary = unary_.data() + first * C;
    double delta_sum = 0.0;
    std::size_t changes = 0;
    // Accepted changes wait in a batch: their rows are read only then, and
    // seldom in the cache, so a batch's loads overlap instead of stalling
    // the loop one change at a time (annealing at a million sites, against
    // updating at once, alternating: 0.31 → 0.28 s on one thread, 0.19 →
    // 0.17 s on two).
    constexpr std::size_t batch = 32;
    SiteIndex moved[batch], row_first[batch], row_end[batch];
    Word moves[batch];
    std::size_t pending = 0;
    auto flush = [&] {
      for (std::size_t j = 0; j < pending; ++j) row_first[j] = rowstart[moved[j]], row_end[j] = rowstart[moved[j] + 1];
      for (std::size_t j = 0; j < pending; ++j)
        for (SiteIndex e = row_first[j]; e < row_end[j]; ++e) __builtin_prefetch(position + column[e]);
      for (std::size_t j = 0; j < pending; ++j)
        for (SiteIndex e = row_first[j]; e < row_end[j]; ++e) __builtin_prefetch(words + position[column[e]], 1);
      for (std::size_t j = 0; j < pending; ++j)
        for (SiteIndex e = row_first[j]; e < row_end[j]; ++e) {
          const Word add = moves[j] * cliques[e].triples;
          Word& w = words[position[column[e]]];
          if (shared)
            std::atomic_ref<Word>(w).fetch_add(add, std::memory_order_relaxed);
          else
            w += add;
        }
      pending = 0;
    };
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t p = first + i;
      const SiteIndex s = sites[i];
      const std::uint64_t r = stream_bits(key, s);
      const unsigned cur = xp[p];
      const unsigned prop = proposal<N>(r, cur, C);
      const Word a = words[p];
      const std::int32_t d3 = field<W>(a, prop) - field<W>(a, cur);
      const double* u = unary + i * C;
      const double delta = u[prop] - u[cur] - two_beta * static_cast<double>(d3);
      if (!accepts(table, r, delta * inv_t)) continue;
      xp[p] = static_cast<Label>(prop);
      x[s] = static_cast<Label>(prop);
      delta_sum += delta;
      ++changes;
      moved[pending] = s;
      moves[pending] = (Word{1} << (prop * W)) - (Word{1} << (cur * W));
      if (++pending == batch) flush();
    }
    flush();
    return BlockResult{delta_sum, changes};
  }

  // Every site's position in the colour order, the labels by position, and
  // every position's count word, from the starting labels. By site, reading
  // the neighbour graph's rows front to back; the writes by position go to
  // one window per colour class (ColourClasses orders a class by stretch).
  template <class Word>
  void init_counts(std::vector<Word>& words) {
    const std::vector<SiteIndex>& sites = energy_.graph().colour_classes().sites;
    const std::size_t n = sites.size();
    const std::size_t workers = detail::worker_count(o_.threads, n);
    constexpr std::size_t chunk = std::size_t{1} << 15;
    position_ = std::vector<SiteIndex>(n);
    ordered_labels_ = std::vector<Label>(n);
    words = std::vector<Word>(n);
    SiteIndex* const position = position_.data();
    detail::for_chunks(n, chunk, workers, [&](std::size_t p, std::size_t end, std::size_t, std::size_t) {
      for (; p < end; ++p) position[sites[p]] = static_cast<SiteIndex>(p);
    });
    const unsigned W = counted_bits_;
    detail::for_chunks(n, chunk, workers, [&](std::size_t s, std::size_t end, std::size_t, std::size_t) {
      for (; s < end; ++s) {
        Word a = 0;
        for (SiteIndex e = rowstart_[s]; e < rowstart_[s + 1]; ++e)
          a += Word{cliques_[e].triples} << (W * x_[column_[e]]);
        words[position[s]] = a;
        ordered_labels_[position[s]] = x_[s];
      }
    });
  }

  BlockResult heat_bath(const SiteIndex* sites, std::size_t count, int sweep, double inv_t) const {
    BlockResult out;
    std::vector<double> local(static_cast<std::size_t>(C_)), weight(static_cast<std::size_t>(C_));
    std::vector<long> agree3(static_cast<std::size_t>(C_)), agree2(static_cast<std::size_t>(C_));
    const std::uint64_t key = stream_key(o_.seed, static_cast<std::uint64_t>(sweep));
    for (std::size_t i = 0; i < count; ++i) {
      const SiteIndex s = sites[i];
      const std::uint64_t r = stream_bits(key, s);
      const Label cur = x_[s];
      const double* u = energy_.unary_row(s);
      std::fill(agree3.begin(), agree3.end(), 0);
      std::fill(agree2.begin(), agree2.end(), 0);
      for (SiteIndex e = rowstart_[s], end = rowstart_[s + 1]; e < end; ++e) {
        const Label t = x_[column_[e]];
        agree3[t] += cliques_[e].triples;
        agree2[t] += cliques_[e].pairs;
      }
      double lowest = INFINITY;
      for (int l = 0; l < C_; ++l) {
        local[l] = u[l] - two_beta_ * static_cast<double>(agree3[l]) - two_beta2_ * static_cast<double>(agree2[l]);
        lowest = std::min(lowest, local[l]);
      }
      double sum = 0.0;
      for (int l = 0; l < C_; ++l) sum += weight[l] = std::exp(-(local[l] - lowest) * inv_t);
      double pick = unit_double(r) * sum;
      int chosen = C_ - 1;
      for (int l = 0; l < C_; ++l)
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
  const int C_;
  const double two_beta_, two_beta2_;
  const SiteIndex* rowstart_;
  const SiteIndex* column_;
  const NeighbourCliques* cliques_;
  const unsigned counted_bits_;
  const Kinds kinds_;
  const unsigned field_bits_;
  const bool shared_;
  const std::vector<double> unary_;  // colour order, Metropolis only
  // The counted kind's state: each site's position in the colour order, and,
  // which its sweeps update (hence mutable, as the labels behind x_ are),
  // the labels by position and the count words (32-bit when C·W ≤ 32, else
  // 64-bit).
  std::vector<SiteIndex> position_;
  mutable std::vector<Label> ordered_labels_;
  mutable std::vector<std::uint32_t> words32_;
  mutable std::vector<std::uint64_t> words64_;
};

}  // namespace

OptimizeResult anneal(const Energy& energy, Labelling x, const AnnealOptions& o) {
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
  const Sweeper sweeper(energy, x, o, threads);
  std::vector<BlockResult> block_results(blocks.size());
  const bool update = energy.labels() > 1;

  // Each class's blocks are cut into as many ranges as threads; thread t
  // (the caller is 0) claims blocks one at a time from range t, then from the
  // others' ranges, and waits at the barrier before the next class. Its own
  // range being the same part of every class (the classes are ordered by
  // stretches of site indices, ColourClasses), a thread mostly writes the
  // labels of the same sites, which stay in its cache: with one shared
  // cursor, every label's cache line was written by both cores in turn. At a
  // million sites, two threads: annealing 0.29 → 0.25 s. Claiming, rather than
  // a fixed share, keeps both cores busy when one is slowed (by other
  // processes, or by its blocks' memory); which thread runs a block does not
  // matter to the result.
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
        block_results[b] = sweeper.run(order.sites.data() + blocks[b].first, blocks[b].first,
                                       blocks[b].second - blocks[b].first, sweep, inv_t);
      }
    }
  };
  auto work = [&](PhaseBarrier& sync, std::size_t t) {
    for (;;) {
      sync.arrive_and_wait();  // sweep start (parameters set by thread 0)
      if (stop) return;
      for (std::size_t c = 0; c < classes; ++c) {
        run_class(c, t);
        sync.arrive_and_wait();
      }
    }
  };
  PhaseBarrier sync(threads);
  std::vector<std::jthread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back([&, t] { work(sync, t); });

  double temperature = o.t1;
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
    if (o.on_sweep && !o.on_sweep(SweepInfo{i, o.iterations, temperature, static_cast<double>(running), changes, &x})) {
      result.stopped = true;
      break;
    }
  }
  stop = true;
  sync.arrive_and_wait();  // releases the workers, which see stop and return
  pool.clear();
  result.energy = energy.total(x, static_cast<int>(threads));
  result.labels = std::move(x);
  return result;
}

}  // namespace mrf
