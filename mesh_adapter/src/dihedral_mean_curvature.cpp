// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mesh/dihedral_mean_curvature.hpp>

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include <mrf/error.hpp>

namespace mrf::mesh {

Eigen::VectorXd dihedral_mean_curvature(const SurfaceMesh& mesh) {
  if (mesh.has_garbage()) throw Error("dihedral_mean_curvature: the mesh has removed elements");
  using Vec = Eigen::Vector3d;
  const auto position = [&](SurfaceMesh::Vertex_index v) {
    const Point& p = mesh.point(v);
    return Vec(p.x(), p.y(), p.z());
  };

  // Twice the Newell vector area of each face: its direction is the normal,
  // its length twice the area. Taken about the first corner for precision.
  // The buffers are std::vectors, whose big blocks the executable's operator
  // new gives huge pages (Eigen's own allocations go to malloc, and their
  // 4 KiB page faults cost more than the sums); h holds the edge sums until
  // it becomes the curvature.
  std::vector<Vec> face_normal(mesh.number_of_faces());
  std::vector<double> area(mesh.number_of_vertices(), 0.0);
  for (const auto f : mesh.faces()) {
    Vec sum = Vec::Zero();
    const auto h0 = mesh.halfedge(f);
    const Vec origin = position(mesh.source(h0));
    int corners = 0;
    for (const auto h : mesh.halfedges_around_face(h0)) {
      sum += (position(mesh.source(h)) - origin).cross(position(mesh.target(h)) - origin);
      ++corners;
    }
    face_normal[f.idx()] = sum;
    const double share = 0.5 * sum.norm() / corners;
    for (const auto h : mesh.halfedges_around_face(h0)) area[mesh.target(h).idx()] += share;
  }

  Eigen::VectorXd h = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(mesh.number_of_vertices()));
  for (const auto e : mesh.edges()) {
    if (mesh.is_border(e)) continue;
    const auto he = mesh.halfedge(e);
    const Vec& n1 = face_normal[mesh.face(he).idx()];
    const Vec& n2 = face_normal[mesh.face(mesh.opposite(he)).idx()];
    const Vec edge = position(mesh.target(he)) - position(mesh.source(he));
    const double length = edge.norm();
    // n1 x n2 is parallel to the edge, along he exactly where the edge is convex
    // (he runs counter-clockwise in face(he)); atan2 ignores the common scale.
    const double beta = std::atan2(n1.cross(n2).dot(edge), n1.dot(n2) * length);
    h[mesh.source(he).idx()] += beta * length;
    h[mesh.target(he).idx()] += beta * length;
  }

  for (Eigen::Index v = 0; v < h.size(); ++v) {
    const double a = area[static_cast<std::size_t>(v)];
    h[v] = a > 0 ? h[v] / (4 * a) : 0.0;
  }
  return h;
}

}  // namespace mrf::mesh
