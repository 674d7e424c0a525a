// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Helpers shared by the curvature, jet and roughness tests.

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include <CGAL/IO/OFF.h>
#include <Eigen/Core>

#include "mrf/mesh/surface_mesh.hpp"
#include "test_paths.hpp"

namespace mrf::mesh::test {

inline Eigen::Vector3d point_of(const SurfaceMesh& m, std::size_t i) {
  const Point& p = m.point(SurfaceMesh::Vertex_index(static_cast<std::uint32_t>(i)));
  return {p.x(), p.y(), p.z()};
}

inline SurfaceMesh scaled(const SurfaceMesh& mesh, double s) {
  SurfaceMesh out = mesh;
  for (auto v : out.vertices()) {
    const Point& p = out.point(v);
    out.point(v) = Point(s * p.x(), s * p.y(), s * p.z());
  }
  return out;
}

/// Reads a sample mesh with CGAL's reader (the project reader lives elsewhere).
inline SurfaceMesh sample_mesh(const std::string& name) {
  SurfaceMesh m;
  const std::string path = std::string(mrf::test::data_dir()) + "/" + name;
  if (!CGAL::IO::read_OFF(path, m)) m.clear();
  return m;
}

/// Portable uniform double in [-1, 1) from a 64-bit Mersenne twister.
inline double uniform_pm1(std::mt19937_64& rng) {
  return 2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53 - 1.0;
}

/// Moves every vertex with predicate(i) along its radial direction (|p| on a
/// sphere) or a seeded random direction by amplitude × U(-1, 1).
template <class Pred>
SurfaceMesh add_noise(const SurfaceMesh& mesh, double amplitude, std::uint64_t seed, Pred pred) {
  SurfaceMesh out = mesh;
  std::mt19937_64 rng(seed);
  for (auto v : out.vertices()) {
    Eigen::Vector3d d(uniform_pm1(rng), uniform_pm1(rng), uniform_pm1(rng));
    const double a = amplitude * uniform_pm1(rng);
    if (!pred(v.idx())) continue;
    const Point& p = out.point(v);
    d.normalize();
    out.point(v) = Point(p.x() + a * d.x(), p.y() + a * d.y(), p.z() + a * d.z());
  }
  return out;
}

}  // namespace mrf::mesh::test
