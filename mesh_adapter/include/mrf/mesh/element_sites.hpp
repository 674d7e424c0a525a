// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file element_sites.hpp
/// The Markov random field whose sites are the vertices, the edges or the faces
/// of a mesh: which element is site i, and the cliques between sites.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include <mrf/enum_names.hpp>
#include <mrf/site_graph.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/surface_mesh.hpp>

namespace mrf::mesh {

/// The mesh element that carries one site (and one label) each.
enum class SiteKind { vertex, edge, face };

/// The names of the site kinds, each with the cliques its sites form.
inline constexpr std::array<EnumName<SiteKind>, 3> site_kind_names{{
    {SiteKind::vertex, "vertex", "neighbours along edges, triangles as 3-site cliques"},
    {SiteKind::edge, "edge", "edges of a triangle as a 3-site clique; order by (smaller, larger) vertex index"},
    {SiteKind::face, "face", "faces sharing an edge as 2-site cliques"},
}};

/// Parses a name of site_kind_names (exact, lower case).
/// \param name  site kind name
/// \throws mrf::Error "sites 'NAME': unknown site kind (known: vertex, edge, face)"
SiteKind parse_site_kind(std::string_view name);

/// The name of kind in site_kind_names: "vertex", "edge" or "face".
constexpr std::string_view to_string(SiteKind kind) { return enum_name(site_kind_names, kind); }

/// Number of sites of that kind: #V, #E or #F.
/// \param mesh  mesh without removed elements
/// \throws mrf::Error if the mesh has garbage (removed, uncollected elements)
std::size_t site_count(const SurfaceMesh& mesh, SiteKind kind);

/// The edges of mesh in edge-site order: sorted by (smaller vertex index,
/// larger vertex index) lexicographically. Edge site i is entry i.
/// \param mesh  mesh without removed elements
/// \returns #E edge indices
/// \throws mrf::Error if the mesh has garbage
std::vector<SurfaceMesh::Edge_index> ordered_edges(const SurfaceMesh& mesh);

/// The two vertex indices {smaller, larger} of every edge, in edge-site order
/// (the same order as ordered_edges; the list is strictly increasing).
/// \param mesh  mesh without removed elements
/// \returns #E pairs
/// \throws mrf::Error if the mesh has garbage
std::vector<std::array<std::uint32_t, 2>> edge_vertex_pairs(const SurfaceMesh& mesh);

/// The entry of input_sites for an input element that carries no site.
inline constexpr SiteIndex no_site = std::numeric_limits<SiteIndex>::max();

/// The site of every element of the input file, so that an output can keep one
/// entry per input element (the CLI writes label -1 for those without a site).
///
/// - vertex: every vertex of the file is a site: entry j is j.
/// - face: entry j is the site of face j of the file (Face_index(j - s), s the
///   skipped faces before it), or no_site for a skipped face.
/// - edge: the input edges are the vertex pairs {a, b}, a < b, joined by a
///   side of at least one face of the file, kept or skipped (a side with equal
///   ends joins nothing), sorted by (a, b). Entry j is the site of input edge
///   j, or no_site for an edge that lies in skipped faces only. Without
///   skipped faces the input edges are the edge sites, in the same order.
///
/// \param input          mesh as read_mesh returns it
/// \param edge_vertices  if not null, edge kind only: receives the pair
///                       {a, b} of every input edge, in input edge order
/// \returns one entry per input element, strictly increasing where not no_site
/// \throws mrf::Error if the mesh has garbage
std::vector<SiteIndex> input_sites(const MeshInput& input, SiteKind kind,
                                   std::vector<std::array<std::uint32_t, 2>>* edge_vertices = nullptr);

/// Site graph of a labelling of one kind of mesh element.
///
/// - vertex: vertex_site_graph(mesh) (vertex_sites.hpp): site i is
///   Vertex_index(i), one 3-site clique per triangle (polygons fan-triangulated),
///   no 2-site cliques.
/// - face: site i is Face_index(i), i.e. the i-th face kept from the input
///   file; one 2-site clique {f, g} (f < g) per interior edge, listed in
///   edge-site order; no 3-site cliques. So the neighbours of a face are the
///   faces it shares an edge with (a triangle of a closed mesh has 3), and
///   faces that share only a vertex are not neighbours. A halfedge mesh has at
///   most two faces per edge, so every clique is a pair.
/// - edge: site i is ordered_edges(mesh)[i]. A triangle gives one 3-site clique
///   of its three edges (in the order of the face's halfedges). A face with
///   k > 3 edges gives k 2-site cliques, one per pair of consecutive edges
///   around the polygon (e_j, e_j+1 mod k), and no 3-site clique: the edges
///   of a polygon are thus a ring, not all mutual neighbours. On a triangle
///   mesh the neighbours of an edge are the other edges of its one or two
///   triangles (4 for an interior edge, 2 for a border edge); isolated
///   vertices have no edge and so no site.
///
/// Cliques are listed in face order (edge kind) or mesh edge index order (face kind).
/// \param mesh     mesh without removed elements (as read_mesh returns it)
/// \param threads  threads for the build (0 = all cores); the graph is the same for any number
/// \returns site_count(mesh, kind)-site graph
/// \throws mrf::Error if the mesh has garbage or more than 2^32 - 1 elements, or threads < 0
SiteGraph site_graph(const SurfaceMesh& mesh, SiteKind kind, int threads = 1);

}  // namespace mrf::mesh
