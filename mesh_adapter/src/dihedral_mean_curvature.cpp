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
  std::vector<Vec> face_normal(mesh.number_of_faces());
  Eigen::VectorXd area = Eigen::VectorXd::Zero(mesh.number_of_vertices());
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

  Eigen::VectorXd sum = Eigen::VectorXd::Zero(mesh.number_of_vertices());
  for (const auto e : mesh.edges()) {
    if (mesh.is_border(e)) continue;
    const auto h = mesh.halfedge(e);
    const Vec& n1 = face_normal[mesh.face(h).idx()];
    const Vec& n2 = face_normal[mesh.face(mesh.opposite(h)).idx()];
    const Vec edge = position(mesh.target(h)) - position(mesh.source(h));
    const double length = edge.norm();
    // n1 x n2 is parallel to the edge, along h exactly where the edge is convex
    // (h runs counter-clockwise in face(h)); atan2 ignores the common scale.
    const double beta = std::atan2(n1.cross(n2).dot(edge), n1.dot(n2) * length);
    sum[mesh.source(h).idx()] += beta * length;
    sum[mesh.target(h).idx()] += beta * length;
  }

  Eigen::VectorXd h(mesh.number_of_vertices());
  for (Eigen::Index v = 0; v < h.size(); ++v) h[v] = area[v] > 0 ? sum[v] / (4 * area[v]) : 0.0;
  return h;
}

}  // namespace mrf::mesh
