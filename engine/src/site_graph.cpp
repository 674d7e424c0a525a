#include <mrf/site_graph.hpp>

#include <algorithm>
#include <utility>
#include <limits>
#include <string>

#include <mrf/error.hpp>

#include <mrf/detail/huge_pages.hpp>

namespace mrf {
namespace {

// Counting-sort style incidence index: offsets[s]..offsets[s+1] into incidence.
template <std::size_t K>
void build_incidence(std::size_t n, const std::vector<std::array<SiteIndex, K>>& cliques,
                     std::vector<std::uint32_t>& offsets, std::vector<std::uint32_t>& incidence) {
  detail::reserve_huge(offsets, n + 1);
  offsets.assign(n + 1, 0);
  for (const auto& c : cliques)
    for (SiteIndex s : c) ++offsets[s + 1];
  for (std::size_t s = 0; s < n; ++s) offsets[s + 1] += offsets[s];
  detail::reserve_huge(incidence, offsets[n]);
  incidence.resize(offsets[n]);
  std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
  for (std::uint32_t i = 0; i < cliques.size(); ++i)
    for (SiteIndex s : cliques[i]) incidence[fill[s]++] = i;
}

// The other K − 1 sites of each K-site clique of s, in clique order, in the
// layout of the incidence index (offsets count cliques): the rows then read
// them consecutively, where clique indices would send them to the clique
// list in random order (a cache miss per entry, a sixth of building a face
// graph).
template <std::size_t K>
void build_other_sites(std::size_t n, const std::vector<std::array<SiteIndex, K>>& cliques,
                       std::vector<std::uint32_t>& offsets, std::vector<SiteIndex>& other) {
  detail::reserve_huge(offsets, n + 1);
  offsets.assign(n + 1, 0);
  for (const auto& c : cliques)
    for (SiteIndex s : c) ++offsets[s + 1];
  for (std::size_t s = 0; s < n; ++s) offsets[s + 1] += offsets[s];
  detail::reserve_huge(other, (K - 1) * std::size_t{offsets[n]});
  other.resize((K - 1) * std::size_t{offsets[n]});
  std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
  for (const auto& c : cliques)
    for (std::size_t a = 0; a < K; ++a) {
      SiteIndex* o = &other[(K - 1) * std::size_t{fill[c[a]]++}];
      for (std::size_t b = 0; b < K; ++b)
        if (b != a) *o++ = c[b];
    }
}

template <std::size_t K>
void check_cliques(std::size_t n, const std::vector<std::array<SiteIndex, K>>& cliques,
                   const char* kind) {
  if (cliques.size() > std::numeric_limits<std::uint32_t>::max())
    throw Error(std::string("too many ") + kind + " cliques");
  for (std::size_t i = 0; i < cliques.size(); ++i) {
    const auto& c = cliques[i];
    for (std::size_t a = 0; a < K; ++a) {
      if (c[a] >= n)
        throw Error(std::string(kind) + " clique " + std::to_string(i) + ": site " +
                    std::to_string(c[a]) + " out of range (" + std::to_string(n) + " sites)");
      for (std::size_t b = a + 1; b < K; ++b)
        if (c[a] == c[b])
          throw Error(std::string(kind) + " clique " + std::to_string(i) + ": site " +
                      std::to_string(c[a]) + " repeated");
    }
  }
}

// Insertion sort: rows hold about a dozen keys, where it beats std::sort.
void sort_small(std::uint64_t* a, std::size_t n) {
  if (n > 32) return std::sort(a, a + n);
  for (std::size_t i = 1; i < n; ++i) {
    const std::uint64_t v = a[i];
    std::size_t j = i;
    for (; j > 0 && a[j - 1] > v; --j) a[j] = a[j - 1];
    a[j] = v;
  }
}

}  // namespace

SiteGraph::SiteGraph(std::size_t sites, std::vector<Pair> pairs, std::vector<Triple> triples)
    : sites_(sites), pairs_(std::move(pairs)), triples_(std::move(triples)) {
  if (sites_ >= std::numeric_limits<SiteIndex>::max()) throw Error("too many sites");
  check_cliques(sites_, pairs_, "2-site");
  check_cliques(sites_, triples_, "3-site");

  // Row by row from a temporary index of the other sites of each clique of s
  // (52 bytes per site of a triangle mesh, the directed clique edges, and no
  // global sort): gather them, sort them, merge equal ones into one edge with
  // its counts. (Rows built on two threads into
  // buffers joined afterwards measured slower on two cores, 0.209 s against
  // 0.119 s for a million sites, and used 50 bytes per site more: one thread.)
  std::vector<SiteIndex> rowstart(sites_ + 1, 0), targets;
  std::vector<NeighbourCliques> props;
  {
    Index tri, pr;  // the other sites of each clique (build_other_sites)
    build_other_sites(sites_, triples_, tri.offsets, tri.entries);
    build_other_sites(sites_, pairs_, pr.offsets, pr.entries);
    // A site's summed counts are its entries in these indexes: 2 per 3-site
    // clique, 1 per 2-site clique.
    for (std::size_t s = 0; s < sites_; ++s) {
      max_clique_sums_.triples =
          std::max<std::uint64_t>(max_clique_sums_.triples, 2 * std::uint64_t{tri.offsets[s + 1] - tri.offsets[s]});
      max_clique_sums_.pairs =
          std::max<std::uint64_t>(max_clique_sums_.pairs, std::uint64_t{pr.offsets[s + 1] - pr.offsets[s]});
    }
    // An upper bound: reserved pages that are never written cost no memory.
    const std::size_t bound = tri.entries.size() + pr.entries.size();
    detail::reserve_huge(targets, bound);
    detail::reserve_huge(props, bound);
    std::vector<std::uint64_t> row;  // (site << 1) | is_pair
    for (std::size_t s = 0; s < sites_; ++s) {
      row.clear();
      for (std::size_t k = 2 * std::size_t{tri.offsets[s]}; k < 2 * std::size_t{tri.offsets[s + 1]}; ++k)
        row.push_back(std::uint64_t{tri.entries[k]} << 1);
      for (SiteIndex v : pr.of(static_cast<SiteIndex>(s))) row.push_back((std::uint64_t{v} << 1) | 1);
      sort_small(row.data(), row.size());
      for (std::size_t a = 0; a < row.size();) {
        const SiteIndex u = static_cast<SiteIndex>(row[a] >> 1);
        std::size_t b = a, in_pairs = 0;
        for (; b < row.size() && (row[b] >> 1) == u; ++b) in_pairs += row[b] & 1;
        const std::size_t in_triples = b - a - in_pairs;
        if (in_triples > std::numeric_limits<std::uint16_t>::max() ||
            in_pairs > std::numeric_limits<std::uint16_t>::max())
          throw Error("sites " + std::to_string(s) + " and " + std::to_string(u) + " share more than 65535 cliques");
        targets.push_back(u);
        props.push_back({static_cast<std::uint16_t>(in_triples), static_cast<std::uint16_t>(in_pairs)});
        a = b;
      }
      if (targets.size() >= std::numeric_limits<SiteIndex>::max()) throw Error("too many neighbour relations");
      rowstart[s + 1] = static_cast<SiteIndex>(targets.size());
    }
  }
  std::vector<SiteIndex> sources;
  detail::reserve_huge(sources, targets.size());
  for (std::size_t s = 0; s < sites_; ++s) sources.insert(sources.end(), rowstart[s + 1] - rowstart[s], static_cast<SiteIndex>(s));
  rowstart = {};
  // Boost takes over targets and props (swapped in, not copied); sorted by
  // source already, its in-place histogram sort moves nothing.
  graph_ = NeighbourGraph(boost::construct_inplace_from_sources_and_targets, sources, targets, props,
                          static_cast<SiteIndex>(sites_));
}

const SiteGraph::Incidence& SiteGraph::incidence() const {
  static const Incidence none;  // moved-from graphs
  if (!incidence_) return none;
  std::call_once(incidence_->built, [this] {
    build_incidence(sites_, pairs_, incidence_->pairs.offsets, incidence_->pairs.entries);
    build_incidence(sites_, triples_, incidence_->triples.offsets, incidence_->triples.entries);
  });
  return *incidence_;
}

}  // namespace mrf
