// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Implementation detail, not installed: the neighbour graph of a SiteGraph as
// a Boost.Graph (VertexListGraph, IncidenceGraph, AdjacencyGraph), through
// Boost's public customisation points (graph_traits, property_map and free
// functions found by argument-dependent lookup). Boost's algorithms then read
// the SiteGraph's own CSR arrays, with no copy of the graph: vertices are the
// sites 0..n-1 in index order, the out-edges of s lead to neighbours(s) in
// their order, the vertex index is the site index.

#include <cstddef>
#include <utility>

#include <boost/graph/graph_traits.hpp>
#include <boost/graph/properties.hpp>
#include <boost/iterator/counting_iterator.hpp>
#include <boost/iterator/transform_iterator.hpp>
#include <boost/property_map/property_map.hpp>

#include <mrf/site_graph.hpp>

namespace mrf::detail {

/// A directed neighbour relation source -> target.
struct NeighbourEdge {
  SiteIndex source = 0, target = 0;
  friend bool operator==(const NeighbourEdge&, const NeighbourEdge&) = default;
};

/// The edge s -> t of each neighbour t of s.
struct EdgeFrom {
  SiteIndex source = 0;
  NeighbourEdge operator()(SiteIndex t) const { return {source, t}; }
};

struct SiteGraphTraversal : boost::vertex_list_graph_tag, boost::incidence_graph_tag, boost::adjacency_graph_tag {};

}  // namespace mrf::detail

namespace boost {

template <>
struct graph_traits<mrf::SiteGraph> {
  using vertex_descriptor = mrf::SiteIndex;
  using edge_descriptor = mrf::detail::NeighbourEdge;
  using directed_category = directed_tag;  // both directions stored
  using edge_parallel_category = disallow_parallel_edge_tag;
  using traversal_category = mrf::detail::SiteGraphTraversal;
  using vertex_iterator = counting_iterator<mrf::SiteIndex>;
  using adjacency_iterator = const mrf::SiteIndex*;
  using out_edge_iterator = transform_iterator<mrf::detail::EdgeFrom, const mrf::SiteIndex*, mrf::detail::NeighbourEdge,
                                               mrf::detail::NeighbourEdge>;
  using vertices_size_type = std::size_t;
  using edges_size_type = std::size_t;
  using degree_size_type = std::size_t;
  using in_edge_iterator = void;
  using edge_iterator = void;
  static vertex_descriptor null_vertex() { return static_cast<mrf::SiteIndex>(-1); }
};

template <>
struct property_map<mrf::SiteGraph, vertex_index_t> {
  using type = typed_identity_property_map<mrf::SiteIndex>;
  using const_type = type;
};

}  // namespace boost

namespace mrf {

// Found by argument-dependent lookup from Boost's algorithms.
inline std::size_t num_vertices(const SiteGraph& g) { return g.size(); }
inline auto vertices(const SiteGraph& g) {
  using It = boost::graph_traits<SiteGraph>::vertex_iterator;
  return std::pair{It(0), It(static_cast<SiteIndex>(g.size()))};
}
inline auto adjacent_vertices(SiteIndex s, const SiteGraph& g) {
  const auto row = g.neighbours(s);
  return std::pair{row.data(), row.data() + row.size()};
}
inline auto out_edges(SiteIndex s, const SiteGraph& g) {
  using It = boost::graph_traits<SiteGraph>::out_edge_iterator;
  const auto row = g.neighbours(s);
  return std::pair{It(row.data(), detail::EdgeFrom{s}), It(row.data() + row.size(), detail::EdgeFrom{s})};
}
inline std::size_t out_degree(SiteIndex s, const SiteGraph& g) { return g.degree(s); }
inline SiteIndex source(const detail::NeighbourEdge& e, const SiteGraph&) { return e.source; }
inline SiteIndex target(const detail::NeighbourEdge& e, const SiteGraph&) { return e.target; }
inline boost::typed_identity_property_map<SiteIndex> get(boost::vertex_index_t, const SiteGraph&) { return {}; }

}  // namespace mrf
