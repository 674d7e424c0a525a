// SPDX-License-Identifier: GPL-3.0-or-later
#include "dihedral_angles.hpp"

#include <cmath>

namespace mrf::mesh::detail {

Vector newell(const SurfaceMesh& mesh, SurfaceMesh::Face_index f) {
  double x = 0, y = 0, z = 0;
  for (const auto h : mesh.halfedges_around_face(mesh.halfedge(f))) {
    const Point& p = mesh.point(mesh.source(h));
    const Point& q = mesh.point(mesh.target(h));
    x += (p.y() - q.y()) * (p.z() + q.z());
    y += (p.z() - q.z()) * (p.x() + q.x());
    z += (p.x() - q.x()) * (p.y() + q.y());
  }
  return Vector(x, y, z);
}

Vector unit(const Vector& v) {
  const double length = std::sqrt(v.squared_length());
  return length > 0 ? v / length : Vector(0, 0, 0);
}

std::vector<double> signed_dihedral_angles(const SurfaceMesh& mesh) {
  std::vector<Vector> normal(mesh.number_of_faces());
  for (const auto f : mesh.faces()) normal[f.idx()] = unit(newell(mesh, f));
  std::vector<double> angle(mesh.number_of_edges(), 0.0);
  for (const auto e : mesh.edges()) {
    if (mesh.is_border(e)) continue;
    const auto h = mesh.halfedge(e, 0);
    const Vector& n1 = normal[mesh.face(h).idx()];
    const Vector& n2 = normal[mesh.face(mesh.opposite(h)).idx()];
    const Vector u = unit(mesh.point(mesh.target(h)) - mesh.point(mesh.source(h)));
    const double sine = CGAL::scalar_product(CGAL::cross_product(n1, n2), u);
    const double cosine = CGAL::scalar_product(n1, n2);
    if (sine != 0 || cosine != 0) angle[e.idx()] = std::atan2(sine, cosine);
  }
  return angle;
}

std::vector<double> edge_lengths(const SurfaceMesh& mesh) {
  std::vector<double> length(mesh.number_of_edges());
  for (const auto e : mesh.edges())
    length[e.idx()] = std::sqrt(CGAL::squared_distance(mesh.point(mesh.vertex(e, 0)), mesh.point(mesh.vertex(e, 1))));
  return length;
}

}  // namespace mrf::mesh::detail
