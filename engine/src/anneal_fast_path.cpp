// SPDX-License-Identifier: GPL-3.0-or-later
#include "anneal_fast_path.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

#include <mrf/detail/parallel.hpp>
#include <mrf/random.hpp>

namespace mrf::detail {
namespace {

// Bounds of −ln(u) over buckets of the uniforms u = k·2^−32 (k a 32-bit
// integer), by the top bucket_bits bits of k: for u in [b/B, (b+1)/B),
// −ln(u) lies in (−ln((b+1)/B), −ln(b/B)]. The bounds are widened by 1e-9,
// far beyond the rounding of log and exp, so that z < lo ⇒ exp(−z) > u and
// z ≥ hi ⇒ exp(−z) ≤ u.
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

// The Metropolis decision `u < exp(−z)` of the generic kernel, u from the
// high 32 bits of r, decided by the table except for the z within a
// bucket's bounds (about one proposal in a thousand), which call exp.
inline bool accepts(const AcceptTable& table, std::uint64_t r, double z) {
  const std::uint64_t bits = r >> 32;
  const std::size_t bucket = static_cast<std::size_t>(bits >> (32 - AcceptTable::bucket_bits));
  if (z < table.lo[bucket]) return true;
  if (z >= table.hi[bucket]) return false;
  return static_cast<double>(bits) * 0x1.0p-32 < std::exp(-z);
}

}  // namespace

bool CountedMetropolis::applies(const Energy& energy, const AnnealOptions& options) {
  const SiteGraph& graph = energy.graph();
  return options.update == SiteUpdate::metropolis && graph.pairs().empty() && !graph.weighted() &&
         PackedCounts::fits(energy.labels(), graph.max_clique_sums().triples);
}

CountedMetropolis::CountedMetropolis(const Energy& energy, Labelling& x, const AnnealOptions& options, bool shared)
    : energy_(energy), x_(x), seed_(options.seed), shared_(shared), C_(static_cast<unsigned>(energy.labels())),
      two_beta_(2.0 * energy.beta()), packed_(energy.labels()) {
  const SiteGraph& graph = energy.graph();
  const std::span<const SiteIndex> offsets = graph.neighbour_offsets(), neighbours = graph.neighbour_sites();
  const std::span<const NeighbourCliques> cliques = graph.neighbour_cliques();
  const std::vector<SiteIndex>& sites = graph.colour_classes().sites;
  const std::size_t n = sites.size();
  const std::size_t workers = worker_count(options.threads, n);
  constexpr std::size_t chunk = std::size_t{1} << 15;
  std::vector<SiteIndex> position(n);  // site → its position in the colour order
  rows_.resize(n + 1);
  rows_[0] = 0;
  for (std::size_t p = 0; p < n; ++p) rows_[p + 1] = rows_[p] + (offsets[sites[p] + 1] - offsets[sites[p]]);
  neighbours_.resize(rows_[n]);
  words_.resize(n);
  unary_.resize(n * C_);
  for_chunks(n, chunk, workers, [&](std::size_t p, std::size_t end, std::size_t, std::size_t) {
    for (; p < end; ++p) {
      position[sites[p]] = static_cast<SiteIndex>(p);
      std::copy_n(energy.unary_row(sites[p]), C_, unary_.data() + p * C_);
    }
  });
  for_chunks(n, chunk, workers, [&](std::size_t p, std::size_t end, std::size_t, std::size_t) {
    for (; p < end; ++p) {
      const SiteIndex s = sites[p];
      std::uint64_t word = 0;
      Neighbour* row = neighbours_.data() + rows_[p];
      for (SiteIndex e = offsets[s]; e < offsets[s + 1]; ++e, ++row) {
        word += cliques[e].triples * packed_.unit(x_[neighbours[e]]);
        *row = {position[neighbours[e]], cliques[e].triples};
      }
      words_[p] = word;
    }
  });
}

BlockResult CountedMetropolis::run(const SiteIndex* sites, std::size_t first, std::size_t count, int sweep,
                                   double inv_t) const {
  Label* const x = x_.data();  // locals: the label stores may alias any member
  std::uint64_t* const words = words_.data();
  const SiteIndex* const rows = rows_.data() + first;
  const Neighbour* const neighbours = neighbours_.data();
  const double* const unary = unary_.data() + first * C_;
  const AcceptTable& table = accept_table();
  const std::uint64_t key = stream_key(seed_, static_cast<std::uint64_t>(sweep));
  BlockResult out;
  for (std::size_t i = 0; i < count; ++i) {
    const SiteIndex s = sites[i];
    const std::uint64_t r = stream_bits(key, s);
    const unsigned cur = x[s];
    const unsigned prop = propose(r, cur, C_);
    const std::uint64_t word = words[first + i];
    const std::int32_t d3 =
        packed_.count(word, static_cast<Label>(prop)) - packed_.count(word, static_cast<Label>(cur));
    const double* u = unary + i * C_;
    const double delta = u[prop] - u[cur] - two_beta_ * d3;
    if (!accepts(table, r, delta * inv_t)) continue;
    x[s] = static_cast<Label>(prop);
    out.delta += delta;
    ++out.changes;
    const std::uint64_t move = packed_.unit(static_cast<Label>(prop)) - packed_.unit(static_cast<Label>(cur));
    for (SiteIndex e = rows[i]; e < rows[i + 1]; ++e) {
      std::uint64_t& w = words[neighbours[e].position];
      const std::uint64_t add = neighbours[e].triples * move;
      if (shared_)
        std::atomic_ref<std::uint64_t>(w).fetch_add(add, std::memory_order_relaxed);
      else
        w += add;
    }
  }
  return out;
}

}  // namespace mrf::detail
