// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The Metropolis sweep of graphs of 3-site cliques only (triangle meshes),
// from per-site count words kept up to date as labels change.
// Internal: not part of the library's interface.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <mrf/anneal.hpp>
#include <mrf/random.hpp>

#include "packed_counts.hpp"

namespace mrf::detail {

/// The proposed label: uniform among the C − 1 labels other than cur, from
/// the low 32 bits of r (the high 32 give the uniform of the decision).
inline unsigned propose(std::uint64_t r, unsigned cur, unsigned C) {
  const unsigned prop = cur + 1 + below(r, C - 1);  // < 2C
  return prop >= C ? prop - C : prop;
}

/// What the updates of a block of sites changed: the sum of the accepted Δ,
/// in site order, and the number of changed labels.
struct BlockResult {
  double delta = 0.0;
  std::size_t changes = 0;
};

/// Metropolis updates that read no neighbour's label. Every position p of the
/// colour order holds a word of PackedCounts, count l being Σ_t T_st [x_t = l]
/// over the neighbours t of its site s, so that Δ needs the site's own word
/// only; an accepted change from c to l adds T_st·(unit(l) − unit(c)) to each
/// neighbour's word. Few proposals are accepted on a mesh, so this reads far
/// less than gathering every neighbour's label. The words hold exact integers,
/// so Δ, the decisions and the sums are those of the generic kernel.
class CountedMetropolis {
 public:
  /// True for Metropolis updates on an unweighted graph with 3-site cliques
  /// only whose count sums fit PackedCounts (a weighted graph's sums are not
  /// integers; it takes the generic kernel).
  static bool applies(const Energy& energy, const AnnealOptions& options);

  /// From the labels x (which run() then updates); shared: blocks run on
  /// several threads at once (the adds to the words are then atomic).
  CountedMetropolis(const Energy& energy, Labelling& x, const AnnealOptions& options, bool shared);

  /// Updates sites[0, count), positions first.. of the colour order, in sweep
  /// `sweep` at temperature 1 / inv_t. A neighbour is never in the site's
  /// colour class, so no word is read while another block may add to it.
  BlockResult run(const SiteIndex* sites, std::size_t first, std::size_t count, int sweep, double inv_t) const;

 private:
  const Energy& energy_;
  Labelling& x_;
  const std::uint64_t seed_;
  const bool shared_;
  const unsigned C_;
  const double two_beta_;
  const PackedCounts packed_;
  // A neighbour relation as an accepted move updates it: the neighbour's
  // position in the colour order and the 3-site cliques the two share.
  struct Neighbour {
    SiteIndex position;
    std::uint32_t triples;
  };
  // The neighbour rows, by position like the words: the row of position p is
  // [rows_[p], rows_[p + 1]) of neighbours_. A block reads its sites' rows in
  // the order it updates them, instead of through each site's index.
  std::vector<SiteIndex> rows_;
  std::vector<Neighbour> neighbours_;
  mutable std::vector<std::uint64_t> words_;       // by position
  std::vector<double> unary_;                      // the unary rows by position (n by C)
};

/// Where heat-bath updates add the distribution they draw from (the sampler
/// of marginals.hpp): n·C values, row-major; every heat-bath update of sweep
/// `from` or later adds e^{−U_s(l)/T} / Σ_m e^{−U_s(m)/T} to entry s·C + l.
/// A site is updated by one block per sweep, so the sums are the same for any
/// thread count.
struct ConditionalSums {
  double* sums = nullptr;  // null: nothing is added
  int from = 1;
};

/// anneal, with the fast path used where it applies unless fast_path is false
/// (the results are the same; the tests compare them), and with the heat-bath
/// conditionals added to `tally`.
OptimizeResult anneal(const Energy& energy, Labelling labels, const AnnealOptions& options, bool fast_path,
                      ConditionalSums tally = {});

}  // namespace mrf::detail
