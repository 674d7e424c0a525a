// SPDX-License-Identifier: GPL-3.0-or-later
#include "mrf/mesh/generate.hpp"

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/subdivision_method_3.h>

#include "mrf/error.hpp"

namespace mrf::mesh {
namespace {

using Tri = std::array<std::size_t, 3>;

SurfaceMesh build(const std::vector<Point>& points, const std::vector<Tri>& tris, const char* who) {
  SurfaceMesh mesh;
  mesh.reserve(points.size(), 3 * tris.size() / 2 + points.size(), tris.size());
  for (const Point& p : points) mesh.add_vertex(p);
  for (const Tri& t : tris) {
    const auto f = mesh.add_face(SurfaceMesh::Vertex_index(t[0]), SurfaceMesh::Vertex_index(t[1]),
                                 SurfaceMesh::Vertex_index(t[2]));
    if (f == SurfaceMesh::null_face()) throw Error(std::string(who) + ": internal error, non-manifold face");
  }
  return mesh;
}

// The two triangles of grid quad (a, b, c, d), counter-clockwise.
void quad(std::vector<Tri>& tris, std::size_t a, std::size_t b, std::size_t c, std::size_t d) {
  tris.push_back({a, b, c});
  tris.push_back({a, c, d});
}

}  // namespace

SurfaceMesh icosphere(int subdivisions, double R) {
  if (subdivisions < 0 || subdivisions > 9)
    throw Error("icosphere: subdivisions must be in [0, 9], got " + std::to_string(subdivisions));
  if (!(R > 0.0) || !std::isfinite(R)) throw Error("icosphere: radius must be > 0");
  const double t = std::numbers::phi;
  std::vector<std::array<double, 3>> pts = {
      {-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Tri> tris = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                           {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                           {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                           {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  auto normalise = [](std::array<double, 3>& p) {
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (double& x : p) x /= n;
  };
  for (auto& p : pts) normalise(p);
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> mid;
    auto midpoint = [&](std::size_t a, std::size_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      std::array<double, 3> p = {pts[a][0] + pts[b][0], pts[a][1] + pts[b][1], pts[a][2] + pts[b][2]};
      normalise(p);
      pts.push_back(p);
      mid.emplace(key, pts.size() - 1);
      return pts.size() - 1;
    };
    std::vector<Tri> next;
    next.reserve(4 * tris.size());
    for (const Tri& f : tris) {
      const std::size_t ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    tris = std::move(next);
  }
  // Make every face outward (the table above is, this only guards it).
  for (Tri& f : tris) {
    const auto& a = pts[f[0]];
    const auto& b = pts[f[1]];
    const auto& c = pts[f[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    if (n[0] * (a[0] + b[0] + c[0]) + n[1] * (a[1] + b[1] + c[1]) + n[2] * (a[2] + b[2] + c[2]) < 0)
      std::swap(f[1], f[2]);
  }
  std::vector<Point> points;
  points.reserve(pts.size());
  for (const auto& p : pts) points.emplace_back(R * p[0], R * p[1], R * p[2]);
  return build(points, tris, "icosphere");
}

SurfaceMesh torus(double R, double r, int nu, int nv) {
  if (!(r > 0.0) || !(R > r) || !std::isfinite(R)) throw Error("torus: need R > r > 0");
  if (nu < 3 || nv < 3) throw Error("torus: need nu >= 3 and nv >= 3");
  const double two_pi = 2.0 * std::numbers::pi;
  std::vector<Point> points;
  points.reserve(static_cast<std::size_t>(nu) * nv);
  for (int i = 0; i < nu; ++i) {
    const double u = two_pi * i / nu;
    for (int j = 0; j < nv; ++j) {
      const double th = two_pi * j / nv;
      const double rho = R + r * std::cos(th);
      points.emplace_back(rho * std::cos(u), rho * std::sin(u), r * std::sin(th));
    }
  }
  auto id = [&](int i, int j) { return static_cast<std::size_t>((i % nu) * nv + (j % nv)); };
  std::vector<Tri> tris;
  tris.reserve(2 * points.size());
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) quad(tris, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  return build(points, tris, "torus");
}

SurfaceMesh cylinder(double R, double height, int nu, int nv) {
  if (!(R > 0.0) || !(height > 0.0) || !std::isfinite(R) || !std::isfinite(height))
    throw Error("cylinder: need R > 0 and height > 0");
  if (nu < 3 || nv < 1) throw Error("cylinder: need nu >= 3 and nv >= 1");
  const double two_pi = 2.0 * std::numbers::pi;
  std::vector<Point> points;
  points.reserve(static_cast<std::size_t>(nu) * (nv + 1));
  for (int i = 0; i < nu; ++i) {
    const double u = two_pi * i / nu;
    for (int j = 0; j <= nv; ++j)
      points.emplace_back(R * std::cos(u), R * std::sin(u), height * (static_cast<double>(j) / nv - 0.5));
  }
  auto id = [&](int i, int j) { return static_cast<std::size_t>((i % nu) * (nv + 1) + j); };
  std::vector<Tri> tris;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) quad(tris, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  return build(points, tris, "cylinder");
}

SurfaceMesh loop_subdivide(const SurfaceMesh& mesh, int levels) {
  if (levels < 0) throw Error("loop_subdivide: levels must be >= 0, got " + std::to_string(levels));
  if (mesh.has_garbage()) throw Error("loop_subdivide: the mesh has removed elements");
  if (!CGAL::is_triangle_mesh(mesh)) throw Error("loop_subdivide: the mesh has non-triangular faces");
  SurfaceMesh out = mesh;
  if (levels > 0)
    CGAL::Subdivision_method_3::Loop_subdivision(out, CGAL::parameters::number_of_iterations(levels));
  return out;
}

}  // namespace mrf::mesh
