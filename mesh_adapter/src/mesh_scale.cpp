// SPDX-License-Identifier: GPL-3.0-or-later
#include "mrf/mesh/mesh_scale.hpp"

#include <algorithm>
#include <cmath>

#include <CGAL/Bbox_3.h>

namespace mrf::mesh {

double bounding_box_max_side(const SurfaceMesh& mesh) {
  if (mesh.number_of_vertices() == 0) return 0.0;
  CGAL::Bbox_3 box;
  for (const auto v : mesh.vertices()) box += mesh.point(v).bbox();
  return std::max({box.x_span(), box.y_span(), box.z_span()});
}

double mean_edge_length(const SurfaceMesh& mesh) {
  if (mesh.number_of_edges() == 0) return 0.0;
  double sum = 0.0;
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge(e);
    sum += std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(h)), mesh.point(mesh.target(h))));
  }
  return sum / static_cast<double>(mesh.number_of_edges());
}

}  // namespace mrf::mesh
