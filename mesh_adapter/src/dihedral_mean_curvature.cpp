// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mesh/dihedral_mean_curvature.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include <mrf/error.hpp>

#include "threads.hpp"

namespace mrf::mesh {

namespace {

// Runs compute(i) for i in [0, n) on up to `threads` threads and then, in
// increasing i, gather(i) on the calling thread, a block of elements at a
// time: compute writes only what belongs to i, gather does the additions
// that element i makes to shared sums, in the order of a plain loop.
template <class Compute, class Gather>
void blocked(std::size_t n, unsigned threads, Compute&& compute, Gather&& gather) {
  constexpr std::size_t block = std::size_t{1} << 18, chunk = std::size_t{1} << 14;
  for (std::size_t first = 0; first < n; first += block) {
    const std::size_t size = std::min(block, n - first);
    mrf::detail::for_chunks(size, chunk, mrf::detail::worker_count(threads, size / chunk + 1),
                            [&](std::size_t begin, std::size_t end, std::size_t, std::size_t) {
                              for (std::size_t i = begin; i < end; ++i) compute(first + i);
                            });
    for (std::size_t i = first; i < first + size; ++i) gather(i);
  }
}

}  // namespace

Eigen::VectorXd dihedral_mean_curvature(const SurfaceMesh& mesh, unsigned threads) {
  if (mesh.has_garbage()) throw Error("dihedral_mean_curvature: the mesh has removed elements");
  using Vec = Eigen::Vector3d;
  const auto position = [&](SurfaceMesh::Vertex_index v) {
    const Point& p = mesh.point(v);
    return Vec(p.x(), p.y(), p.z());
  };

  // Twice the Newell vector area of each face: its direction is the normal,
  // its length twice the area. Taken about the first corner for precision.
  // The normals and shares on threads; the shares added to the vertices in
  // face order, whatever the thread count.
  std::vector<Vec> face_normal(mesh.number_of_faces());
  std::vector<double> share(std::min<std::size_t>(mesh.number_of_faces(), std::size_t{1} << 18));
  Eigen::VectorXd area = Eigen::VectorXd::Zero(mesh.number_of_vertices());
  const auto face = [](std::size_t i) { return SurfaceMesh::Face_index(static_cast<SurfaceMesh::size_type>(i)); };
  blocked(
      mesh.number_of_faces(), threads,
      [&](std::size_t i) {
        Vec sum = Vec::Zero();
        const auto h0 = mesh.halfedge(face(i));
        const Vec origin = position(mesh.source(h0));
        int corners = 0;
        for (const auto h : mesh.halfedges_around_face(h0)) {
          sum += (position(mesh.source(h)) - origin).cross(position(mesh.target(h)) - origin);
          ++corners;
        }
        face_normal[i] = sum;
        share[i % share.size()] = 0.5 * sum.norm() / corners;
      },
      [&](std::size_t i) {
        const double s = share[i % share.size()];
        for (const auto h : mesh.halfedges_around_face(mesh.halfedge(face(i)))) area[mesh.target(h).idx()] += s;
      });

  Eigen::VectorXd sum = Eigen::VectorXd::Zero(mesh.number_of_vertices());
  std::vector<double> turn(std::min<std::size_t>(mesh.number_of_edges(), std::size_t{1} << 18));
  const auto edge = [](std::size_t i) { return SurfaceMesh::Edge_index(static_cast<SurfaceMesh::size_type>(i)); };
  blocked(
      mesh.number_of_edges(), threads,
      [&](std::size_t i) {
        const auto e = edge(i);
        if (mesh.is_border(e)) return;
        const auto h = mesh.halfedge(e);
        const Vec& n1 = face_normal[mesh.face(h).idx()];
        const Vec& n2 = face_normal[mesh.face(mesh.opposite(h)).idx()];
        const Vec along = position(mesh.target(h)) - position(mesh.source(h));
        const double length = along.norm();
        // n1 x n2 is parallel to the edge, along h exactly where the edge is convex
        // (h runs counter-clockwise in face(h)); atan2 ignores the common scale.
        const double beta = std::atan2(n1.cross(n2).dot(along), n1.dot(n2) * length);
        turn[i % turn.size()] = beta * length;
      },
      [&](std::size_t i) {
        const auto e = edge(i);
        if (mesh.is_border(e)) return;
        const auto h = mesh.halfedge(e);
        sum[mesh.source(h).idx()] += turn[i % turn.size()];
        sum[mesh.target(h).idx()] += turn[i % turn.size()];
      });

  Eigen::VectorXd h(mesh.number_of_vertices());
  for (Eigen::Index v = 0; v < h.size(); ++v) h[v] = area[v] > 0 ? sum[v] / (4 * area[v]) : 0.0;
  return h;
}

}  // namespace mrf::mesh
