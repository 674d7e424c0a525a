// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mesh/vertex_sites.hpp>

#include <algorithm>
#include <iterator>
#include <limits>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/detail/parallel.hpp>

namespace mrf::mesh {

SiteGraph vertex_site_graph(const SurfaceMesh& mesh, int threads) {
  // With garbage, Vertex_index(i) would not be the i-th vertex.
  if (mesh.has_garbage())
    throw Error("vertex_site_graph: the mesh has removed elements; call collect_garbage() first");
  if (mesh.number_of_vertices() >= std::numeric_limits<SiteIndex>::max())
    throw Error("vertex_site_graph: too many vertices");
  if (threads < 0) throw Error("vertex_site_graph: threads must be >= 0");

  // The triples of faces [begin, end), written from `out` on (a pointer or an inserter).
  auto fan = [&](std::size_t begin, std::size_t end, auto out) {
    std::vector<SiteIndex> ring;
    for (std::size_t i = begin; i < end; ++i) {
      const auto h0 = mesh.halfedge(SurfaceMesh::Face_index(static_cast<SurfaceMesh::size_type>(i)));
      const auto h1 = mesh.next(h0), h2 = mesh.next(h1);
      if (mesh.next(h2) == h0) {  // triangle: the common case, without the ring
        *out++ = {SiteIndex(mesh.target(h0).idx()), SiteIndex(mesh.target(h1).idx()), SiteIndex(mesh.target(h2).idx())};
        continue;
      }
      ring.clear();
      for (const auto v : mesh.vertices_around_face(h0)) ring.push_back(SiteIndex(v.idx()));
      for (std::size_t k = 1; k + 1 < ring.size(); ++k) *out++ = {ring[0], ring[k], ring[k + 1]};
    }
  };
  const std::size_t F = mesh.number_of_faces();
  constexpr std::size_t chunk = std::size_t{1} << 16;
  const std::size_t chunks = detail::chunk_count(F, chunk);
  const std::size_t workers = detail::worker_count(threads, chunks);
  std::vector<Triple> triples;
  triples.reserve(F);  // a triangle mesh has exactly F triples; polygons add more
  if (workers == 1) {
    fan(0, F, std::back_inserter(triples));
  } else {
    // First as if every face were a triangle (a triple per face, at its
    // index), the common case, in one pass over chunks of faces; a chunk that
    // meets a polygon says so.
    triples.resize(F);
    std::vector<char> polygon(chunks, 0);
    detail::for_chunks(F, chunk, workers, [&](std::size_t i, std::size_t end, std::size_t c, std::size_t) {
      for (; i < end; ++i) {
        const auto h0 = mesh.halfedge(SurfaceMesh::Face_index(static_cast<SurfaceMesh::size_type>(i)));
        const auto h1 = mesh.next(h0), h2 = mesh.next(h1);
        if (mesh.next(h2) != h0) {
          polygon[c] = 1;
          return;
        }
        triples[i] = {SiteIndex(mesh.target(h0).idx()), SiteIndex(mesh.target(h1).idx()),
                      SiteIndex(mesh.target(h2).idx())};
      }
    });
    if (std::find(polygon.begin(), polygon.end(), 1) != polygon.end()) {
      // Polygons: count each chunk's triples, then write them at their final
      // place (the same list in the same order as one thread's).
      std::vector<std::size_t> first(chunks + 1, 0);
      detail::for_chunks(F, chunk, workers, [&](std::size_t i, std::size_t end, std::size_t c, std::size_t) {
        std::size_t count = 0;
        for (; i < end; ++i)
          count += mesh.degree(SurfaceMesh::Face_index(static_cast<SurfaceMesh::size_type>(i))) - 2;
        first[c + 1] = count;
      });
      for (std::size_t c = 0; c < chunks; ++c) first[c + 1] += first[c];
      triples.resize(first[chunks]);
      detail::for_chunks(F, chunk, workers, [&](std::size_t begin, std::size_t end, std::size_t c, std::size_t) {
        fan(begin, end, triples.data() + first[c]);
      });
    }
  }
  return SiteGraph(mesh.number_of_vertices(), {}, std::move(triples), threads);
}

}  // namespace mrf::mesh
