// SPDX-License-Identifier: GPL-3.0-or-later
#include "mrf/mesh/generate.hpp"

#include <algorithm>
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
                           {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};  // every face outward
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
    std::vector<Tri> next;  // four children of each face, with its orientation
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

SurfaceMesh dumbbell(double R, double r, double neck, int nu, int nv) {
  if (!(r > 0.0) || !(R > r) || !std::isfinite(R) || !(neck > 0.0) || !std::isfinite(neck))
    throw Error("dumbbell: need R > r > 0 and neck > 0");
  if (nu < 3 || nv < 2) throw Error("dumbbell: need nu >= 3 and nv >= 2");
  // The profile (ρ, z) from the pole at −z to the one at +z, without the poles.
  const double h = std::sqrt(R * R - r * r), c = neck / 2 + h;
  const double crease = std::numbers::pi - std::asin(r / R);  // polar angle of the ring ρ = r
  const int m = std::max(1, static_cast<int>(std::lround(neck / (R * crease / nv))));
  std::vector<std::array<double, 2>> profile;
  for (int j = 1; j <= nv; ++j) {
    const double phi = crease * j / nv;
    profile.push_back({R * std::sin(phi), -c - R * std::cos(phi)});
  }
  for (int k = 1; k < m; ++k) profile.push_back({r, -neck / 2 + neck * k / m});
  for (int j = nv; j >= 1; --j) profile.push_back({profile[j - 1][0], -profile[j - 1][1]});
  profile[static_cast<std::size_t>(nv) - 1] = {r, -neck / 2};  // the creases exactly on the neck
  profile[profile.size() - static_cast<std::size_t>(nv)] = {r, neck / 2};

  const double two_pi = 2.0 * std::numbers::pi;
  const std::size_t rings = profile.size();
  std::vector<Point> points;
  points.reserve(rings * nu + 2);
  points.emplace_back(0.0, 0.0, -c - R);
  for (const auto& [rho, z] : profile)
    for (int i = 0; i < nu; ++i) points.emplace_back(rho * std::cos(two_pi * i / nu), rho * std::sin(two_pi * i / nu), z);
  points.emplace_back(0.0, 0.0, c + R);
  const std::size_t top = points.size() - 1;
  auto id = [&](std::size_t ring, int i) { return 1 + ring * nu + static_cast<std::size_t>(i % nu); };
  std::vector<Tri> tris;
  for (int i = 0; i < nu; ++i) tris.push_back({0, id(0, i + 1), id(0, i)});
  for (std::size_t a = 0; a + 1 < rings; ++a)
    for (int i = 0; i < nu; ++i) quad(tris, id(a, i), id(a, i + 1), id(a + 1, i + 1), id(a + 1, i));
  for (int i = 0; i < nu; ++i) tris.push_back({id(rings - 1, i), id(rings - 1, i + 1), top});
  return build(points, tris, "dumbbell");
}

SurfaceMesh l_prism(int n) {
  if (n < 1 || n > 256) throw Error("l_prism: need 1 <= n <= 256, got " + std::to_string(n));
  // The boundary squares of a set of n³-grid cubes, each facing out of the set.
  const auto inside = [n](int i, int j, int k) {
    return k >= 0 && k < n && i >= 0 && j >= 0 && ((i < 2 * n && j < n) || (i < n && j < 2 * n));
  };
  std::map<std::array<int, 3>, std::size_t> index;
  std::vector<Point> points;
  const auto vertex = [&](std::array<int, 3> p) {
    const auto [it, added] = index.emplace(p, points.size());
    if (added) points.emplace_back(double(p[0]) / n, double(p[1]) / n, double(p[2]) / n);
    return it->second;
  };
  std::vector<Tri> tris;
  for (int i = 0; i < 2 * n; ++i)
    for (int j = 0; j < 2 * n; ++j)
      for (int k = 0; k < n; ++k) {
        if (!inside(i, j, k)) continue;
        const std::array<int, 3> cell = {i, j, k};
        for (int d = 0; d < 3; ++d)
          for (int side = 0; side < 2; ++side) {
            std::array<int, 3> next = cell;
            next[d] += side ? 1 : -1;
            if (inside(next[0], next[1], next[2])) continue;
            // Corners base, base + e1, base + e1 + e2, base + e2 have normal
            // e1 × e2 = e_d (axes d, d+1, d+2 cyclic): outward on the + side.
            const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
            std::array<int, 3> p0 = cell;
            p0[d] += side;
            std::array<int, 3> p1 = p0, p2 = p0, p3 = p0;
            ++p1[d1];
            ++p2[d1], ++p2[d2];
            ++p3[d2];
            const std::size_t a = vertex(p0), b = vertex(p1), c = vertex(p2), e = vertex(p3);
            if (side) quad(tris, a, b, c, e);
            else quad(tris, a, e, c, b);
          }
      }
  return build(points, tris, "l_prism");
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
