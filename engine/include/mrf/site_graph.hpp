// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file site_graph.hpp
/// The sites of a Markov random field and their cliques, with no mesh knowledge.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>


namespace mrf {

/// Index of a site (vertex, edge or face of a mesh; node of a graph).
using SiteIndex = std::uint32_t;
/// A 2-site clique (an edge of the neighbourhood graph).
using Pair = std::array<SiteIndex, 2>;
/// A 3-site clique (a triangle of a mesh).
using Triple = std::array<SiteIndex, 3>;

/// The multiplicities of one neighbour relation s -> t: how many 3-site and
/// how many 2-site cliques contain both s and t. The Potts prior of eqs.
/// (6)-(8) reads only these two numbers (their weighted sums, NeighbourWeights,
/// on a weighted graph).
struct NeighbourCliques {
  std::uint16_t triples = 0;
  std::uint16_t pairs = 0;
};

/// The weighted multiplicities of one neighbour relation s -> t: the sums of
/// the weights w_c of the 3-site and of the 2-site cliques c that contain both
/// s and t. On an unweighted graph they equal NeighbourCliques' counts.
struct NeighbourWeights {
  double triples = 0.0;
  double pairs = 0.0;
};

/// Sums of NeighbourCliques counts (wider than one edge's 16 bits).
struct NeighbourCliqueSums {
  std::uint64_t triples = 0;
  std::uint64_t pairs = 0;
};

/// The sites in colour classes: no two sites of a class are neighbours, so a
/// class can be updated in parallel. Class c is sites[begin[c], begin[c + 1]),
/// ordered by stretch of 65,536 site indices (s >> 16), then by degree
/// (degrees of 15 and more alike), then by site: threads that each take a
/// part of every class then write the labels of the same sites class after
/// class, and a sweep meets neighbour loops of equal length in long runs,
/// whose ends the processor predicts (the order within a class does not
/// change a sweep).
struct ColourClasses {
  std::vector<SiteIndex> sites;     ///< n sites, class by class
  std::vector<std::size_t> begin;   ///< #classes + 1 offsets into sites
};

/// n sites, their explicit 2- and 3-site clique lists, and the neighbour graph (two sites are neighbours when
/// they share a clique) in compressed sparse rows.
///
/// The neighbour graph stores both directions of every relation: row s lists
/// every neighbour of s once, in increasing order, and entry k of the rows
/// carries the multiplicities of its relation (NeighbourCliques). It has
/// #E < 2^32 − 1 entries (twice the number of neighbour pairs).
///
/// Cliques are unordered: (a, b, c) and (b, c, a) are the same clique; a
/// clique listed twice counts twice. A clique may not repeat a site.
///
/// Every clique c carries a weight w_c ≥ 0 (1 unless given) that scales its
/// term of the prior: U(x) = Σ_s [α_{x_s} + E_obs] + β Σ_{3-cliques} w_c γ(c)
/// + β₂ Σ_{2-cliques} w_c γ(c) (model.hpp). A weight of 2 is the clique listed
/// twice; a weight of 0 removes its cost but keeps the neighbour relation. A
/// weighted graph (some weight ≠ 1) also stores, per relation, the weighted
/// sums of its cliques (NeighbourWeights, 16 bytes): the Potts prior reads
/// those instead of the integer counts, which stay the clique multiplicities.
/// An unweighted graph stores neither weights nor sums, so it costs and
/// computes exactly what it would without weights.
///
class SiteGraph {
 public:
  SiteGraph() = default;

  /// Builds the graph.
  /// \param sites    number of sites n (sites without cliques are allowed)
  /// \param pairs    2-site cliques, #P entries with indices in [0, n)
  /// \param triples  3-site cliques, #T entries with indices in [0, n)
  /// \param threads  threads for the build (0 = all cores); the graph is the
  ///                 same for any number (it is built in fixed chunks of sites)
  /// \throws mrf::Error naming the clique on an index >= n or a repeated site
  SiteGraph(std::size_t sites, std::vector<Pair> pairs, std::vector<Triple> triples, int threads = 1);

  /// Builds the graph with clique weights.
  /// \param pair_weights    empty (every weight 1) or #P weights, pair_weights[i] of pairs[i]
  /// \param triple_weights  empty (every weight 1) or #T weights, triple_weights[i] of triples[i]
  /// \throws mrf::Error as the unweighted constructor, and naming the clique
  ///         whose weight is negative or not finite, or on a weight list of
  ///         another length than its clique list
  SiteGraph(std::size_t sites, std::vector<Pair> pairs, std::vector<double> pair_weights,
            std::vector<Triple> triples, std::vector<double> triple_weights, int threads = 1);

  /// The same sites and cliques with new weights (same rules as the weighted
  /// constructor), without rebuilding the neighbour graph; the result shares
  /// the colouring of *this, which depends on the cliques only.
  SiteGraph with_weights(std::vector<double> pair_weights, std::vector<double> triple_weights,
                         int threads = 1) const;

  /// Number of sites n.
  std::size_t size() const { return sites_; }
  /// All 2-site cliques (#P).
  const std::vector<Pair>& pairs() const { return pairs_; }
  /// All 3-site cliques (#T).
  const std::vector<Triple>& triples() const { return triples_; }

  /// True when some clique's weight differs from 1.
  bool weighted() const { return !pair_weights_.empty() || !triple_weights_.empty(); }
  /// The weights of the 2-site cliques, #P entries (all 1 on an unweighted graph).
  std::span<const double> pair_weights() const;
  /// The weights of the 3-site cliques, #T entries (all 1 on an unweighted graph).
  std::span<const double> triple_weights() const;

  /// Row offsets of the neighbour graph, n + 1 entries, offsets[0] = 0 and
  /// offsets[n] = #E: row s is entries [offsets[s], offsets[s + 1]) of
  /// neighbour_sites() and neighbour_cliques().
  std::span<const std::uint32_t> neighbour_offsets() const { return offsets_; }
  /// The neighbours of every site, row by row: #E site indices in [0, n).
  std::span<const SiteIndex> neighbour_sites() const { return neighbour_sites_; }
  /// The multiplicities of every neighbour relation, row by row: #E entries,
  /// entry k for the relation of its row's site to neighbour_sites()[k].
  std::span<const NeighbourCliques> neighbour_cliques() const { return neighbour_cliques_; }
  /// The weighted multiplicities of every neighbour relation, row by row, in
  /// the layout of neighbour_cliques(): #E entries on a weighted graph, none
  /// on an unweighted one (whose weighted sums are the counts).
  std::span<const NeighbourWeights> neighbour_weights() const { return neighbour_weights_; }
  /// The neighbours of site s in increasing order, degree(s) entries.
  std::span<const SiteIndex> neighbours(SiteIndex s) const {
    return {neighbour_sites_.data() + offsets_[s], neighbour_sites_.data() + offsets_[s + 1]};
  }
  /// The multiplicities of the relations of site s, degree(s) entries:
  /// entry k for neighbours(s)[k].
  std::span<const NeighbourCliques> cliques_with(SiteIndex s) const {
    return {neighbour_cliques_.data() + offsets_[s], neighbour_cliques_.data() + offsets_[s + 1]};
  }
  /// Number of neighbours of site s.
  std::size_t degree(SiteIndex s) const { return offsets_[s + 1] - offsets_[s]; }
  /// The largest, over the sites s, of Σ_t triples(s, t) and of Σ_t pairs(s, t)
  /// (cliques_with(s) summed over the neighbours of s: twice the 3-site
  /// cliques containing s, and its 2-site cliques). Counters packed into
  /// 16-bit fields per label hold a site's counts when both are ≤ 65535.
  const NeighbourCliqueSums& max_clique_sums() const { return max_clique_sums_; }

  /// The greedy colouring of the neighbour graph by Boost's
  /// sequential_vertex_coloring (sites in index order, each taking the
  /// smallest colour no neighbour has), as colour classes. Computed on first
  /// use, once, thread-safely (4 bytes per site), so that the annealing of a
  /// pipeline can have it computed beforehand on another thread; copies share it.
  const ColourClasses& colour_classes() const;

 private:
  struct Ones {
    std::once_flag built;
    std::vector<double> ones;  // max(#P, #T) entries
  };
  std::span<const double> weights(const std::vector<double>& stored, std::size_t count) const;
  void set_weights(std::vector<double> pair_weights, std::vector<double> triple_weights, int threads);
  struct Colouring {
    std::once_flag built;
    ColourClasses classes;
  };

  std::size_t sites_ = 0;
  std::vector<Pair> pairs_;
  std::vector<Triple> triples_;
  std::shared_ptr<Colouring> colouring_ = std::make_shared<Colouring>();
  std::shared_ptr<Ones> ones_ = std::make_shared<Ones>();
  std::vector<double> pair_weights_, triple_weights_;  // both empty, or #P and #T, when weighted
  std::vector<NeighbourWeights> neighbour_weights_;    // #E when weighted, else empty
  std::vector<std::uint32_t> offsets_ = {0};  // n + 1
  std::vector<SiteIndex> neighbour_sites_;    // #E
  std::vector<NeighbourCliques> neighbour_cliques_;  // #E
  NeighbourCliqueSums max_clique_sums_;
};

}  // namespace mrf
