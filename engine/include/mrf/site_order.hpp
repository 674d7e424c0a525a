// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file site_order.hpp
/// The order in which the stages of label() keep the sites in memory.
///
/// Every sweep, cut and count reads the labels (and rows) of each site's
/// neighbours. When neighbours have nearby indices those reads stay in cache;
/// when they are scattered over the whole index range — meshes made by
/// subdivision, merging or some exporters, or shuffled — each read is a cache
/// miss, and the sweeps run several times slower. label() can therefore run on
/// a renumbered copy of the graph and give its results back in the input's
/// order.

#include <array>
#include <span>
#include <string_view>
#include <vector>

#include <mrf/enum_names.hpp>
#include <mrf/site_graph.hpp>

namespace mrf {

enum class SiteOrder {
  automatic,      ///< breadth_first when has_poor_locality(graph), else input
  input,          ///< the sites as given
  breadth_first,  ///< renumbered by breadth_first_order
};

inline constexpr std::array<EnumName<SiteOrder>, 3> site_order_names{{
    {SiteOrder::automatic, "auto", "bfs for a large graph whose neighbours are far apart in the input, else input"},
    {SiteOrder::input, "input", "the sites in the input's order"},
    {SiteOrder::breadth_first, "bfs", "the sites renumbered breadth first, for memory locality"},
}};

constexpr std::string_view to_string(SiteOrder o) { return enum_name(site_order_names, o); }
inline SiteOrder parse_site_order(std::string_view name) { return parse_enum(site_order_names, name, "site order"); }

/// True when the graph is large (≥ 2^16 sites) and more than a quarter of its
/// neighbour entries (s, t) have |s − t| > 2^15: the sites a sweep reads
/// together are then far apart in memory. O(#neighbour entries).
bool has_poor_locality(const SiteGraph& graph);

/// A breadth-first order of the sites, component by component (in order of
/// their lowest-indexed site), each from a far site: the last one a first
/// breadth-first search from the component's lowest site reaches; within a
/// level, each site's neighbours in increasing index. order[i] is the input
/// index of the site placed i-th. Neighbours are then at most about one level
/// apart, which on a surface mesh of n sites is O(√n) indices, and starting
/// far keeps the levels narrow. Linear time, deterministic.
std::vector<SiteIndex> breadth_first_order(const SiteGraph& graph);

/// The graph with its sites renumbered: site order[i] of `graph` becomes site
/// i; the cliques keep their weights and are listed by increasing smallest new
/// index, so that loops over them also read nearby sites.
/// \param order a permutation of 0 … n − 1
/// \throws mrf::Error unless order is a permutation of the graph's sites
SiteGraph permute_sites(const SiteGraph& graph, std::span<const SiteIndex> order, int threads = 1);

}  // namespace mrf
