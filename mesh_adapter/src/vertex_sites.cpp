// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mesh/vertex_sites.hpp>

#include <algorithm>
#include <limits>
#include <vector>

#include <mrf/error.hpp>

namespace mrf::mesh {

SiteGraph vertex_site_graph(const SurfaceMesh& mesh, int threads) {
  // With garbage, Vertex_index(i) would not be the i-th vertex.
  if (mesh.has_garbage())
    throw Error("vertex_site_graph: the mesh has removed elements; call collect_garbage() first");
  if (mesh.number_of_vertices() >= std::numeric_limits<SiteIndex>::max())
    throw Error("vertex_site_graph: too many vertices");
  if (threads < 0) throw Error("vertex_site_graph: threads must be >= 0");

  // One triple per triangle, a fan of triples per polygon, in face order.
  const std::size_t F = mesh.number_of_faces();
  std::vector<Triple> triples;
  triples.reserve(F);  // a triangle mesh has exactly F triples; polygons add more
  std::vector<SiteIndex> ring;
  for (const auto f : mesh.faces()) {
    const auto h0 = mesh.halfedge(f);
    const auto h1 = mesh.next(h0), h2 = mesh.next(h1);
    if (mesh.next(h2) == h0) {  // triangle: the common case, without the ring
      triples.push_back({SiteIndex(mesh.target(h0).idx()), SiteIndex(mesh.target(h1).idx()),
                         SiteIndex(mesh.target(h2).idx())});
      continue;
    }
    ring.clear();
    for (const auto v : mesh.vertices_around_face(h0)) ring.push_back(SiteIndex(v.idx()));
    for (std::size_t k = 1; k + 1 < ring.size(); ++k) triples.push_back({ring[0], ring[k], ring[k + 1]});
  }
  return SiteGraph(mesh.number_of_vertices(), {}, std::move(triples), threads);
}

}  // namespace mrf::mesh
