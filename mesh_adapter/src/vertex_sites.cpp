#include <mrf/mesh/vertex_sites.hpp>

#include <limits>
#include <vector>

#include <mrf/error.hpp>

namespace mrf::mesh {

SiteGraph vertex_site_graph(const SurfaceMesh& mesh) {
  // With garbage, Vertex_index(i) would not be the i-th vertex.
  if (mesh.has_garbage())
    throw Error("vertex_site_graph: the mesh has removed elements; call collect_garbage() first");
  if (mesh.number_of_vertices() >= std::numeric_limits<SiteIndex>::max())
    throw Error("vertex_site_graph: too many vertices");

  std::vector<Triple> triples;
  triples.reserve(mesh.number_of_faces());  // exact for a triangle mesh
  std::vector<SiteIndex> ring;
  for (const auto f : mesh.faces()) {
    const auto h0 = mesh.halfedge(f), h1 = mesh.next(h0), h2 = mesh.next(h1);
    if (mesh.next(h2) == h0) {  // triangle: the common case, without the ring
      triples.push_back({SiteIndex(mesh.target(h0).idx()), SiteIndex(mesh.target(h1).idx()),
                         SiteIndex(mesh.target(h2).idx())});
      continue;
    }
    ring.clear();
    for (const auto v : mesh.vertices_around_face(h0)) ring.push_back(SiteIndex(v.idx()));
    for (std::size_t i = 1; i + 1 < ring.size(); ++i) triples.push_back({ring[0], ring[i], ring[i + 1]});
  }
  return SiteGraph(mesh.number_of_vertices(), {}, std::move(triples));
}

}  // namespace mrf::mesh
