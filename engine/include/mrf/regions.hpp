// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file regions.hpp
/// Region growing: connected regions of equal label (Lavoué & Wolf 2008, §7).

#include <cstddef>
#include <cstdint>
#include <vector>

#include <mrf/labelling.hpp>
#include <mrf/site_graph.hpp>

namespace mrf {

struct Regions {
  /// n entries: the region of each site. Regions are numbered in order of
  /// their lowest site index.
  std::vector<std::uint32_t> region;
  /// R entries: sites per region.
  std::vector<std::size_t> sizes;
  /// R entries: the label of each region.
  std::vector<Label> labels;
  std::size_t count() const { return sizes.size(); }
};

/// Connected components of the neighbour graph restricted to edges whose two
/// sites have the same label.
/// \param labels n labels
Regions find_regions(const SiteGraph& graph, const Labelling& labels);

/// Merges every region of fewer than min_size sites into its largest
/// neighbouring region (largest by current size; ties: lower region number),
/// smallest regions first, and returns the relabelled sites. A region with no
/// neighbour (a whole connected component) is kept whatever its size.
/// \param labels n labels
/// \return n labels; find_regions on them gives regions of ≥ min_size sites
///         except for such isolated components
Labelling merge_small_regions(const SiteGraph& graph, Labelling labels, std::size_t min_size);

}  // namespace mrf
