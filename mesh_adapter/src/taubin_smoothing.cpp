// SPDX-License-Identifier: GPL-3.0-or-later
#include "mrf/mesh/taubin_smoothing.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mrf/error.hpp"

namespace mrf::mesh {

SurfaceMesh taubin_smooth(const SurfaceMesh& mesh, const TaubinOptions& o) {
  if (o.iterations < 0) throw Error("taubin_smooth: iterations must be >= 0, got " + std::to_string(o.iterations));
  if (!(o.lambda > 0.0 && o.lambda < 1.0 && o.mu < -o.lambda && std::isfinite(o.mu)))
    throw Error("taubin_smooth: need 0 < lambda < 1 and mu < -lambda, got lambda = " + std::to_string(o.lambda) +
                ", mu = " + std::to_string(o.mu));
  if (mesh.has_garbage()) throw Error("taubin_smooth: the mesh has removed elements; call collect_garbage() first");
  const std::size_t n = mesh.number_of_vertices();
  // Neighbour lists (CSR): border vertices keep only border neighbours.
  std::vector<std::uint32_t> begin(n + 1, 0), nb;
  for (auto v : mesh.vertices()) {
    begin[v.idx()] = static_cast<std::uint32_t>(nb.size());
    if (mesh.halfedge(v) == SurfaceMesh::null_halfedge()) continue;
    const bool border = mesh.is_border(v, true);
    std::size_t first = nb.size();
    for (auto h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh))
      if (!border || mesh.is_border(mesh.edge(h))) nb.push_back(mesh.source(h).idx());
    if (border && nb.size() - first < 2) nb.resize(first);  // a lone border spike stays put
  }
  begin[n] = static_cast<std::uint32_t>(nb.size());

  std::vector<Eigen::Vector3d> p(n), q(n);
  for (auto v : mesh.vertices()) {
    const Point& x = mesh.point(v);
    p[v.idx()] = {x.x(), x.y(), x.z()};
  }
  auto step = [&](double factor) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t b = begin[i], e = begin[i + 1];
      if (b == e) {
        q[i] = p[i];
        continue;
      }
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (std::uint32_t k = b; k < e; ++k) sum += p[nb[k]];
      q[i] = p[i] + factor * (sum / static_cast<double>(e - b) - p[i]);
    }
    p.swap(q);
  };
  for (int it = 0; it < o.iterations; ++it) {
    step(o.lambda);
    step(o.mu);
  }
  SurfaceMesh out = mesh;
  for (auto v : out.vertices()) out.point(v) = Point(p[v.idx()].x(), p[v.idx()].y(), p[v.idx()].z());
  return out;
}

}  // namespace mrf::mesh
