// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/site_graph.hpp>

#include <algorithm>
#include <cmath>
#include <utility>
#include <limits>
#include <memory>
#include <span>
#include <string>

#include <boost/graph/sequential_vertex_coloring.hpp>

#include <mrf/error.hpp>
#include <mrf/format.hpp>

#include "boost_site_graph.hpp"

#include <mrf/detail/parallel.hpp>

namespace mrf {
namespace {

// Colour classes are ordered by stretches of 2^stretch_bits site indices.
constexpr unsigned stretch_bits = 16;

// The other K − 1 sites of each K-site clique of every site s, in clique
// order: entries[(K − 1)·offsets[s], (K − 1)·offsets[s + 1]), offsets
// counting each site's cliques. The rows then read them consecutively, where
// clique indices would send them to the clique list in random order (a cache
// miss per entry, a sixth of building a face graph).
struct OtherSites {
  std::vector<std::uint32_t> offsets;
  // Not zero-filled: its pages are first written by the filling threads, so
  // their page faults are taken in parallel too.
  std::unique_ptr<SiteIndex[]> entries;
  std::size_t width = 0;  // K − 1
  std::span<const SiteIndex> of(std::size_t s) const {
    if (offsets.empty()) return {};
    return {entries.get() + width * offsets[s], entries.get() + width * offsets[s + 1]};
  }
};

template <std::size_t K>
OtherSites build_other_sites(std::size_t n, const std::vector<std::array<SiteIndex, K>>& cliques,
                             std::size_t workers) {
  OtherSites out;
  out.width = K - 1;
  if (cliques.empty()) return out;  // of(s) is empty for every s
  // Parts: contiguous site ranges, one per worker. Every part scans all the
  // cliques and writes only its own sites' entries, in clique order: the
  // same index for any number of parts, and no cache line written by two
  // threads (with clique ranges instead, every site's entries were, and two
  // threads ran no faster than one).
  const std::size_t parts = cliques.size() < (std::size_t{1} << 16) ? 1 : workers;
  auto range = [&](std::size_t w) { return std::pair{n * w / parts, n * (w + 1) / parts}; };
  std::vector<std::uint32_t>& offsets = out.offsets;
  offsets.assign(n + 1, 0);
  detail::run_tasks(parts, parts, [&](std::size_t w, std::size_t) {
    const auto [begin, end] = range(w);
    for (const auto& c : cliques)
      for (SiteIndex s : c)
        if (s >= begin && s < end) ++offsets[s + 1];
  });
  for (std::size_t s = 0; s < n; ++s) offsets[s + 1] += offsets[s];
  const std::size_t size = (K - 1) * std::size_t{offsets[n]};
  out.entries = std::make_unique_for_overwrite<SiteIndex[]>(size);
  SiteIndex* const other = out.entries.get();
  detail::run_tasks(parts, parts, [&](std::size_t w, std::size_t) {
    const auto [begin, end] = range(w);
    std::vector<std::uint32_t> fill(offsets.begin() + begin, offsets.begin() + end);
    for (const auto& c : cliques)
      for (std::size_t a = 0; a < K; ++a) {
        if (c[a] < begin || c[a] >= end) continue;
        SiteIndex* o = &other[(K - 1) * std::size_t{fill[c[a] - begin]++}];
        for (std::size_t b = 0; b < K; ++b)
          if (b != a) *o++ = c[b];
      }
  });
  return out;
}

template <std::size_t K>
void check_cliques(std::size_t n, const std::vector<std::array<SiteIndex, K>>& cliques, const char* kind,
                   std::size_t workers) {
  if (cliques.size() > std::numeric_limits<std::uint32_t>::max())
    throw Error(std::string("too many ") + kind + " cliques");
  // In chunks: for_chunks rethrows the lowest chunk's error, the first bad
  // clique, as a serial scan would.
  detail::for_chunks(cliques.size(), std::size_t{1} << 16, workers, [&](std::size_t begin, std::size_t end, std::size_t,
                                                                          std::size_t) {
    for (std::size_t i = begin; i < end; ++i) {
      const auto& c = cliques[i];
      for (std::size_t a = 0; a < K; ++a) {
        if (c[a] >= n)
          throw Error(std::string(kind) + " clique " + std::to_string(i) + ": site " + std::to_string(c[a]) +
                      " out of range (" + std::to_string(n) + " sites)");
        for (std::size_t b = a + 1; b < K; ++b)
          if (c[a] == c[b])
            throw Error(std::string(kind) + " clique " + std::to_string(i) + ": site " + std::to_string(c[a]) +
                        " repeated");
      }
    }
  });
}

// Throws unless `weights` is empty or holds `count` finite weights >= 0.
void check_weights(const std::vector<double>& weights, std::size_t count, const char* kind) {
  if (weights.empty()) return;
  if (weights.size() != count)
    throw Error(std::to_string(weights.size()) + " weights for " + std::to_string(count) + " " + kind + " cliques");
  for (std::size_t i = 0; i < count; ++i)
    if (!(weights[i] >= 0.0) || !std::isfinite(weights[i]))
      throw Error(std::string(kind) + " clique " + std::to_string(i) + ": weight " + format_number(weights[i]) +
                  " is not a finite number >= 0");
}

// Adds the weight of every K-site clique to its relations' field (NeighbourWeights::*field),
// in clique order. Parts are site ranges, as in build_other_sites: each part
// scans every clique and writes only its own rows, so the sums are the same
// for any number of parts.
template <std::size_t K>
void add_weights(const SiteGraph& g, const std::vector<std::array<SiteIndex, K>>& cliques,
                 const std::vector<double>& weights, double NeighbourWeights::*field, NeighbourWeights* sums,
                 std::size_t workers) {
  if (cliques.empty()) return;
  const std::size_t n = g.size();
  const std::size_t parts = cliques.size() < (std::size_t{1} << 16) ? 1 : workers;
  const std::uint32_t* offsets = g.neighbour_offsets().data();
  const SiteIndex* targets = g.neighbour_sites().data();
  detail::run_tasks(parts, parts, [&](std::size_t w, std::size_t) {
    const std::size_t begin = n * w / parts, end = n * (w + 1) / parts;
    for (std::size_t i = 0; i < cliques.size(); ++i) {
      const auto& c = cliques[i];
      for (std::size_t a = 0; a < K; ++a) {
        if (c[a] < begin || c[a] >= end) continue;
        const SiteIndex* row = targets + offsets[c[a]];
        const SiteIndex* row_end = targets + offsets[c[a] + 1];
        for (std::size_t b = 0; b < K; ++b)
          if (b != a) sums[std::lower_bound(row, row_end, c[b]) - targets].*field += weights[i];
      }
    }
  });
}

}  // namespace

SiteGraph::SiteGraph(std::size_t sites, std::vector<Pair> pairs, std::vector<double> pair_weights,
                     std::vector<Triple> triples, std::vector<double> triple_weights, int threads)
    : SiteGraph(sites, std::move(pairs), std::move(triples), threads) {
  set_weights(std::move(pair_weights), std::move(triple_weights), threads);
}

SiteGraph SiteGraph::with_weights(std::vector<double> pair_weights, std::vector<double> triple_weights,
                                  int threads) const {
  SiteGraph out = *this;  // the weights are replaced; the rest depends on the cliques only
  out.set_weights(std::move(pair_weights), std::move(triple_weights), threads);
  return out;
}

void SiteGraph::set_weights(std::vector<double> pair_weights, std::vector<double> triple_weights, int threads) {
  if (threads < 0) throw Error("threads must be >= 0");
  check_weights(pair_weights, pairs_.size(), "2-site");
  check_weights(triple_weights, triples_.size(), "3-site");
  auto all_ones = [](const std::vector<double>& w) {
    return std::all_of(w.begin(), w.end(), [](double x) { return x == 1.0; });
  };
  pair_weights_.clear();
  triple_weights_.clear();
  neighbour_weights_.clear();
  // Weights of 1 everywhere are the unweighted graph, with its arithmetic.
  if (all_ones(pair_weights) && all_ones(triple_weights)) return;
  pair_weights_ = pair_weights.empty() ? std::vector<double>(pairs_.size(), 1.0) : std::move(pair_weights);
  triple_weights_ = triple_weights.empty() ? std::vector<double>(triples_.size(), 1.0) : std::move(triple_weights);
  neighbour_weights_.resize(neighbour_sites_.size());
  const std::size_t workers = detail::worker_count(threads, std::max(pairs_.size(), triples_.size()) >> 16);
  add_weights(*this, triples_, triple_weights_, &NeighbourWeights::triples, neighbour_weights_.data(), workers);
  add_weights(*this, pairs_, pair_weights_, &NeighbourWeights::pairs, neighbour_weights_.data(), workers);
}

std::span<const double> SiteGraph::weights(const std::vector<double>& stored, std::size_t count) const {
  if (!stored.empty()) return stored;
  static const Ones none;  // moved-from graphs
  const Ones& ones = ones_ ? *ones_ : none;
  if (ones_)
    std::call_once(ones_->built, [&] { ones_->ones.assign(std::max(pairs_.size(), triples_.size()), 1.0); });
  return std::span<const double>(ones.ones).first(std::min(count, ones.ones.size()));
}

std::span<const double> SiteGraph::pair_weights() const { return weights(pair_weights_, pairs_.size()); }
std::span<const double> SiteGraph::triple_weights() const { return weights(triple_weights_, triples_.size()); }

SiteGraph::SiteGraph(std::size_t sites, std::vector<Pair> pairs, std::vector<Triple> triples, int threads)
    : sites_(sites), pairs_(std::move(pairs)), triples_(std::move(triples)) {
  if (sites_ >= std::numeric_limits<SiteIndex>::max()) throw Error("too many sites");
  if (threads < 0) throw Error("threads must be >= 0");
  // Rows are built in chunks of sites, the unit of work of every pass: the
  // graph is the same for any number of threads.
  constexpr std::size_t chunk = std::size_t{1} << 15;
  const std::size_t workers = detail::worker_count(threads, detail::chunk_count(sites_, chunk));
  check_cliques(sites_, pairs_, "2-site", workers);
  check_cliques(sites_, triples_, "3-site", workers);

  // Row by row from a temporary index of the other sites of each clique of s
  // (52 bytes per site of a triangle mesh, and no global sort). A first pass
  // counts each row's distinct neighbours, so that the second can write every
  // chunk's rows in place, in parallel: gather them, sort them, merge equal
  // ones into one edge with its counts.
  std::vector<std::uint32_t>& rowstart = offsets_;
  std::vector<SiteIndex>& targets = neighbour_sites_;
  std::vector<NeighbourCliques>& props = neighbour_cliques_;
  rowstart.resize(sites_ + 1);
  {
    const OtherSites tri = build_other_sites(sites_, triples_, workers);
    const OtherSites pr = build_other_sites(sites_, pairs_, workers);
    // A site's summed counts are its entries in these indexes: 2 per 3-site
    // clique, 1 per 2-site clique.
    for (std::size_t s = 0; s < sites_; ++s) {
      max_clique_sums_.triples = std::max<std::uint64_t>(max_clique_sums_.triples, tri.of(s).size());
      max_clique_sums_.pairs = std::max<std::uint64_t>(max_clique_sums_.pairs, pr.of(s).size());
    }
    auto others = [&](std::size_t s) {
      return std::pair{tri.of(s), pr.of(s)};
    };
    {
      // Distinct neighbours, marked in an array per thread (site → the last
      // row that saw it).
      std::vector<std::vector<SiteIndex>> seen(workers);
      detail::for_chunks(sites_, chunk, workers, [&](std::size_t begin, std::size_t end, std::size_t, std::size_t w) {
        if (seen[w].empty()) seen[w].assign(sites_, std::numeric_limits<SiteIndex>::max());
        SiteIndex* mark = seen[w].data();
        for (std::size_t s = begin; s < end; ++s) {
          SiteIndex degree = 0;
          const auto [t, p] = others(s);
          auto see = [&](SiteIndex u) {
            degree += mark[u] != s;
            mark[u] = static_cast<SiteIndex>(s);
          };
          for (SiteIndex u : t) see(u);
          for (SiteIndex u : p) see(u);
          rowstart[s + 1] = degree;
        }
      });
    }
    rowstart[0] = 0;
    std::uint64_t edges = 0;
    for (std::size_t s = 0; s < sites_; ++s) {
      edges += rowstart[s + 1];
      if (edges >= std::numeric_limits<SiteIndex>::max()) throw Error("too many neighbour relations");
      rowstart[s + 1] = static_cast<SiteIndex>(edges);
    }
    // Zero-filled by std::vector (fresh pages: a third of the build on one
    // thread), each array on a thread of its own.
    detail::run_tasks(std::min<std::size_t>(workers, 2), 2, [&](std::size_t task, std::size_t) {
      if (task == 0)
        targets.resize(edges);
      else
        props.resize(edges);
    });
    detail::for_chunks(sites_, chunk, workers, [&](std::size_t begin, std::size_t end, std::size_t, std::size_t) {
      std::vector<std::uint64_t> row;  // (site << 1) | is_pair
      for (std::size_t s = begin; s < end; ++s) {
        row.clear();
        const auto [t, p] = others(s);
        for (SiteIndex u : t) row.push_back(std::uint64_t{u} << 1);
        for (SiteIndex u : p) row.push_back((std::uint64_t{u} << 1) | 1);
        std::sort(row.begin(), row.end());
        std::size_t k = rowstart[s];
        for (std::size_t a = 0; a < row.size(); ++k) {
          const SiteIndex u = static_cast<SiteIndex>(row[a] >> 1);
          std::size_t b = a, in_pairs = 0;
          for (; b < row.size() && (row[b] >> 1) == u; ++b) in_pairs += row[b] & 1;
          const std::size_t in_triples = b - a - in_pairs;
          if (in_triples > std::numeric_limits<std::uint16_t>::max() ||
              in_pairs > std::numeric_limits<std::uint16_t>::max())
            throw Error("sites " + std::to_string(s) + " and " + std::to_string(u) + " share more than 65535 cliques");
          targets[k] = u;
          props[k] = {static_cast<std::uint16_t>(in_triples), static_cast<std::uint16_t>(in_pairs)};
          a = b;
        }
      }
    });
  }
}

const ColourClasses& SiteGraph::colour_classes() const {
  static const ColourClasses none{{}, {0}};  // moved-from graphs
  if (!colouring_) return none;
  std::call_once(colouring_->built, [this] {
    const std::size_t n = sites_;
    std::vector<SiteIndex> colour(n);
    const std::size_t colours =
        n == 0 ? 0
               : boost::sequential_vertex_coloring(
                     *this, boost::make_iterator_property_map(colour.begin(), get(boost::vertex_index, *this)));
    ColourClasses& out = colouring_->classes;
    // Within a class, sites by stretch of 2^16 indices, then by degree
    // (capped), then by index. Stretches: the annealing's threads each start
    // on their own part of every class, so each keeps writing the labels of
    // the same sites, which then stay in its cache instead of moving between
    // cores. Degrees: a sweep's neighbour loops run the same trip count many
    // times in a row, so their exits are predicted (on an irregular mesh a
    // third of the loops would otherwise end in a mispredicted branch). The
    // order within a class does not change a sweep's result.
    constexpr std::size_t degrees = 16;  // degrees ≥ 15 share the last key
    const std::size_t stretches = (n >> stretch_bits) + 1;
    auto key = [&](std::size_t s) {
      return (colour[s] * stretches + (s >> stretch_bits)) * degrees +
             std::min(degree(static_cast<SiteIndex>(s)), degrees - 1);
    };
    std::vector<std::size_t> fill(colours * stretches * degrees + 1, 0);
    for (std::size_t s = 0; s < n; ++s) ++fill[key(s) + 1];
    for (std::size_t k = 0; k + 1 < fill.size(); ++k) fill[k + 1] += fill[k];
    out.begin.resize(colours + 1);
    for (std::size_t c = 0; c <= colours; ++c) out.begin[c] = fill[c * stretches * degrees];
    out.sites.resize(n);
    for (std::size_t s = 0; s < n; ++s) out.sites[fill[key(s)]++] = static_cast<SiteIndex>(s);
  });
  return colouring_->classes;
}

}  // namespace mrf
