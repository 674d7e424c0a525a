// SPDX-License-Identifier: GPL-3.0-or-later
#include "mrf/mesh/mesh_scale.hpp"

#include <algorithm>
#include <cmath>

namespace mrf::mesh {

double bounding_box_max_side(const SurfaceMesh& mesh) {
  bool first = true;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    for (int i = 0; i < 3; ++i) {
      lo[i] = first ? p[i] : std::min(lo[i], p[i]);
      hi[i] = first ? p[i] : std::max(hi[i], p[i]);
    }
    first = false;
  }
  return std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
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
