// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mesh/element_sites.hpp>

#include <algorithm>
#include <limits>
#include <numeric>
#include <string>
#include <tuple>

#include <mrf/error.hpp>
#include <mrf/format.hpp>
#include <mrf/mesh/vertex_sites.hpp>

namespace mrf::mesh {
namespace {

void check_mesh(const SurfaceMesh& mesh, const char* who) {
  // With garbage, Face_index(i) / Edge_index(i) would not be the i-th element.
  if (mesh.has_garbage())
    throw Error(std::string(who) + ": the mesh has removed elements; call collect_garbage() first");
  const std::size_t limit = std::numeric_limits<SiteIndex>::max();
  if (mesh.number_of_vertices() >= limit || mesh.number_of_edges() >= limit ||
      mesh.number_of_faces() >= limit)
    throw Error(std::string(who) + ": too many mesh elements for 32-bit site indices");
}

struct SortedEdge {
  std::uint32_t low, high;
  SurfaceMesh::Edge_index edge;
};

// The edges sorted by (smaller vertex, larger vertex), ties (a multigraph's) by edge index.
std::vector<SortedEdge> sorted_edges(const SurfaceMesh& mesh) {
  std::vector<SortedEdge> edges;
  edges.reserve(mesh.number_of_edges());
  for (const auto e : mesh.edges()) {
    const std::uint32_t a = mesh.vertex(e, 0).idx(), b = mesh.vertex(e, 1).idx();
    edges.push_back({std::min(a, b), std::max(a, b), e});
  }
  std::sort(edges.begin(), edges.end(), [](const SortedEdge& x, const SortedEdge& y) {
    return std::tie(x.low, x.high, x.edge) < std::tie(y.low, y.high, y.edge);
  });
  return edges;
}

SiteGraph face_site_graph(const SurfaceMesh& mesh, int threads) {
  // One pair per interior edge, in edge index order (the order of the
  // pairs does not change the model).
  std::vector<Pair> pairs;
  pairs.reserve(mesh.number_of_edges());
  for (const auto e : mesh.edges()) {
    if (mesh.is_border(e)) continue;
    const SiteIndex f = mesh.face(mesh.halfedge(e, 0)).idx();
    const SiteIndex g = mesh.face(mesh.halfedge(e, 1)).idx();
    if (f != g) pairs.push_back({std::min(f, g), std::max(f, g)});  // f == g: a face glued to itself
  }
  return SiteGraph(mesh.number_of_faces(), std::move(pairs), {}, threads);
}

SiteGraph edge_site_graph(const SurfaceMesh& mesh, int threads) {
  const std::vector<SortedEdge> edges = sorted_edges(mesh);
  std::vector<SiteIndex> site_of(mesh.number_of_edges());
  for (std::size_t i = 0; i < edges.size(); ++i) site_of[edges[i].edge.idx()] = static_cast<SiteIndex>(i);

  std::vector<Pair> pairs;
  std::vector<Triple> triples;
  triples.reserve(mesh.number_of_faces());
  std::vector<SiteIndex> ring;
  for (const auto f : mesh.faces()) {
    ring.clear();
    for (const auto h : mesh.halfedges_around_face(mesh.halfedge(f))) ring.push_back(site_of[mesh.edge(h).idx()]);
    if (ring.size() == 3) {
      triples.push_back({ring[0], ring[1], ring[2]});
      continue;
    }
    for (std::size_t j = 0; j < ring.size(); ++j) {
      const SiteIndex a = ring[j], b = ring[(j + 1) % ring.size()];
      if (a != b) pairs.push_back({a, b});
    }
  }
  return SiteGraph(edges.size(), std::move(pairs), std::move(triples), threads);
}

}  // namespace

SiteKind parse_site_kind(std::string_view name) {
  for (const auto& [kind, kind_name, help] : site_kind_names)
    if (kind_name == name) return kind;
  throw Error("sites '" + std::string(name) + "': unknown site kind (known: " + join(enum_names(site_kind_names)) + ")");
}

std::size_t site_count(const SurfaceMesh& mesh, SiteKind kind) {
  if (mesh.has_garbage()) throw Error("site_count: the mesh has removed elements; call collect_garbage() first");
  switch (kind) {
    case SiteKind::vertex: return mesh.number_of_vertices();
    case SiteKind::edge: return mesh.number_of_edges();
    case SiteKind::face: return mesh.number_of_faces();
  }
  return 0;
}

std::vector<SurfaceMesh::Edge_index> ordered_edges(const SurfaceMesh& mesh) {
  check_mesh(mesh, "ordered_edges");
  std::vector<SurfaceMesh::Edge_index> out;
  out.reserve(mesh.number_of_edges());
  for (const SortedEdge& e : sorted_edges(mesh)) out.push_back(e.edge);
  return out;
}

std::vector<std::array<std::uint32_t, 2>> edge_vertex_pairs(const SurfaceMesh& mesh) {
  check_mesh(mesh, "edge_vertex_pairs");
  std::vector<std::array<std::uint32_t, 2>> out;
  out.reserve(mesh.number_of_edges());
  for (const SortedEdge& e : sorted_edges(mesh)) out.push_back({e.low, e.high});
  return out;
}

std::vector<SiteIndex> input_sites(const MeshInput& input, SiteKind kind,
                                   std::vector<std::array<std::uint32_t, 2>>* edge_vertices) {
  const SurfaceMesh& mesh = input.mesh;
  check_mesh(mesh, "input_sites");
  std::vector<SiteIndex> sites;
  if (kind == SiteKind::vertex) {
    sites.resize(mesh.number_of_vertices());
    std::iota(sites.begin(), sites.end(), SiteIndex{0});
    return sites;
  }
  if (kind == SiteKind::face) {
    sites.reserve(mesh.number_of_faces() + input.skipped_faces.size());
    SiteIndex next = 0;
    for (const SkippedFace& s : input.skipped_faces) {
      while (sites.size() < s.index) sites.push_back(next++);
      sites.push_back(no_site);
    }
    while (next < mesh.number_of_faces()) sites.push_back(next++);
    return sites;
  }
  // Edges: the mesh's (its edge sites, in order) merged with the sides of
  // skipped faces that the mesh does not have.
  const std::vector<std::array<std::uint32_t, 2>> kept = edge_vertex_pairs(mesh);
  std::vector<std::array<std::uint32_t, 2>> extra;
  for (const SkippedFace& s : input.skipped_faces)
    for (std::size_t k = 0; k < s.vertices.size(); ++k) {
      const std::uint32_t a = s.vertices[k], b = s.vertices[(k + 1) % s.vertices.size()];
      if (a == b) continue;
      if (mesh.halfedge(SurfaceMesh::Vertex_index(a), SurfaceMesh::Vertex_index(b)) != SurfaceMesh::null_halfedge())
        continue;
      extra.push_back({std::min(a, b), std::max(a, b)});
    }
  std::sort(extra.begin(), extra.end());
  extra.erase(std::unique(extra.begin(), extra.end()), extra.end());
  sites.reserve(kept.size() + extra.size());
  if (edge_vertices) edge_vertices->clear(), edge_vertices->reserve(kept.size() + extra.size());
  std::size_t i = 0, x = 0;
  while (i < kept.size() || x < extra.size()) {
    const bool from_mesh = x == extra.size() || (i < kept.size() && kept[i] < extra[x]);
    if (edge_vertices) edge_vertices->push_back(from_mesh ? kept[i] : extra[x]);
    if (from_mesh) sites.push_back(static_cast<SiteIndex>(i++));
    else sites.push_back(no_site), ++x;
  }
  return sites;
}

SiteGraph site_graph(const SurfaceMesh& mesh, SiteKind kind, int threads) {
  switch (kind) {
    case SiteKind::vertex: return vertex_site_graph(mesh, threads);
    case SiteKind::edge: check_mesh(mesh, "site_graph"); return edge_site_graph(mesh, threads);
    case SiteKind::face: check_mesh(mesh, "site_graph"); return face_site_graph(mesh, threads);
  }
  throw Error("site_graph: unknown site kind");
}

}  // namespace mrf::mesh
