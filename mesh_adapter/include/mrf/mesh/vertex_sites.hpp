// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file vertex_sites.hpp
/// The Markov random field whose sites are the vertices of a mesh.

#include <mrf/site_graph.hpp>
#include <mrf/mesh/surface_mesh.hpp>

namespace mrf::mesh {

/// Site graph of the vertex labelling: site i is Vertex_index(i) (#V sites,
/// isolated vertices included, as sites without cliques), each triangle is a
/// 3-site clique, and there are no 2-site cliques. A face with k > 3 vertices
/// is fan-triangulated from its first vertex, (v0, vi, vi+1) for i = 1..k-2,
/// giving k-2 cliques; so on a triangle mesh the neighbours of a vertex are the
/// vertices it shares an edge with, while in a polygon the fan's diagonals add
/// neighbours too. An interior edge lies in two cliques, a border edge in one.
///
/// \param mesh     mesh without removed elements (as read_mesh returns it)
/// \param threads  threads for the build (0 = all cores); the graph is the same for any number
/// \returns #V-site graph with #T = sum over faces of (k - 2) triples, in face order
/// \throws mrf::Error if the mesh has garbage (removed, uncollected elements), or threads < 0
SiteGraph vertex_site_graph(const SurfaceMesh& mesh, int threads = 1);

}  // namespace mrf::mesh
