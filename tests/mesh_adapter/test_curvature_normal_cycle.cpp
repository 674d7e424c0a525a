// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "curvature_test_util.hpp"
#include "mrf/error.hpp"
#include "mrf/mesh/ball_clip.hpp"
#include "mrf/mesh/generate.hpp"
#include "mrf/mesh/normal_cycle_curvature.hpp"

using namespace mrf::mesh;

namespace {

struct Errors {
  double kmax = 0, kmin = 0, mean = 0;
  std::size_t count = 0;
};

}  // namespace

TEST(BallClip, SegmentLengthIsExact) {
  const Eigen::Vector3d c(0, 0, 0);
  EXPECT_NEAR(segment_ball_length({-2, 0, 0}, {2, 0, 0}, c, 1.0), 2.0, 1e-15);
  EXPECT_NEAR(segment_ball_length({0, 0, 0}, {2, 0, 0}, c, 1.0), 1.0, 1e-15);
  EXPECT_NEAR(segment_ball_length({-2, 0.6, 0}, {2, 0.6, 0}, c, 1.0), 1.6, 1e-15);
  EXPECT_EQ(segment_ball_length({-2, 1.5, 0}, {2, 1.5, 0}, c, 1.0), 0.0);
  EXPECT_NEAR(segment_ball_length({0.1, 0, 0}, {0.2, 0, 0}, c, 1.0), 0.1, 1e-15);
}

TEST(BallClip, TriangleAreaMatchesClosedForms) {
  const Eigen::Vector3d o(0, 0, 0);
  // Large triangle containing the disc: area πr².
  EXPECT_NEAR(triangle_ball_area({-10, -10, 0}, {10, -10, 0}, {0, 10, 0}, o, 1.0), std::numbers::pi, 1e-12);
  // Plane at distance 0.6: disc radius 0.8.
  EXPECT_NEAR(triangle_ball_area({-10, -10, 0.6}, {10, -10, 0.6}, {0, 10, 0.6}, o, 1.0),
              std::numbers::pi * 0.64, 1e-12);
  // Triangle inside: its own area.
  EXPECT_NEAR(triangle_ball_area({0.1, 0, 0}, {0.3, 0, 0}, {0.1, 0.2, 0}, o, 1.0), 0.02, 1e-15);
  // Quarter disc: triangle with the right angle at the centre, legs 5.
  EXPECT_NEAR(triangle_ball_area({0, 0, 0}, {5, 0, 0}, {0, 5, 0}, o, 1.0), std::numbers::pi / 4, 1e-12);
  // Half plane y >= 0.5 of the unit disc: segment area acos(h) - h sqrt(1-h²).
  const double h = 0.5;
  EXPECT_NEAR(triangle_ball_area({-50, h, 0}, {50, h, 0}, {0, 100, 0}, o, 1.0),
              std::acos(h) - h * std::sqrt(1 - h * h), 1e-9);
  // Plane misses the ball.
  EXPECT_EQ(triangle_ball_area({-1, -1, 2}, {1, -1, 2}, {0, 1, 2}, o, 1.0), 0.0);
}

// Level 6 (40,962 vertices, edges ~0.016, r = 0.1). Level 5 also passes the
// bounds (mean errors 0.016 / 0.042 / 0.025), with less margin: the ball
// estimate is biased by O(edge / r) because v's own star always lies inside.
TEST(NormalCycle, SphereBallRadius5Percent) {
  const SurfaceMesh m = icosphere(6, 1.0);
  const CurvatureResult c = normal_cycle_curvature(m, {.radius = 0.05});
  const auto n = static_cast<double>(m.number_of_vertices());
  const double emax = (c.kappa_max.array() - 1.0).abs().sum() / n;
  const double emin = (c.kappa_min.array() - 1.0).abs().sum() / n;
  const double eh = (c.mean.array() - 1.0).abs().sum() / n;
  std::cout << "[icosphere(6) p=0.05] mean |kmax-1| = " << emax << ", |kmin-1| = " << emin
            << ", |H-1| = " << eh << ", |K-1| = " << (c.gauss.array() - 1.0).abs().sum() / n << "\n";
  EXPECT_LT(emax, 0.05);
  EXPECT_LT(emin, 0.05);
  EXPECT_LT(eh, 0.03);
  EXPECT_TRUE(c.warnings.empty());
  EXPECT_NEAR(c.radius, 0.05 * 2.0, 1e-3);  // largest bbox side is ~2R
  // Outward normals, orthonormal frames.
  for (Eigen::Index i = 0; i < c.normal.rows(); i += 97) {
    const Eigen::Vector3d p = test::point_of(m, static_cast<std::size_t>(i));
    const Eigen::Vector3d nrm = c.normal.row(i).transpose();
    EXPECT_GT(nrm.dot(p), 0.99);
    EXPECT_NEAR(c.dir_max.row(i).norm(), 1.0, 1e-9);
    EXPECT_NEAR(c.dir_max.row(i).dot(c.dir_min.row(i)), 0.0, 1e-9);
  }
}

TEST(NormalCycle, SphereOneRing) {
  const SurfaceMesh m = icosphere(4, 1.0);
  const CurvatureResult c = normal_cycle_curvature(m, {});
  const auto n = static_cast<double>(m.number_of_vertices());
  const double eh = (c.mean.array() - 1.0).abs().sum() / n;
  std::cout << "[icosphere(4) 1-ring] mean |H-1| = " << eh << "\n";
  EXPECT_LT(eh, 0.05);
  EXPECT_EQ(c.radius, 0.0);
}

TEST(NormalCycle, SphereRadiusScalesWithSphere) {
  const CurvatureResult c = normal_cycle_curvature(icosphere(6, 4.0), {.radius = 0.05});
  EXPECT_NEAR(c.mean.mean(), 0.25, 0.25 * 0.02);
  EXPECT_NEAR(c.radius, 0.05 * 8.0, 1e-2);
}

// Torus R = 2, r = 1, 160 x 80 (bbox largest side 6). p = 0.04 (r = 0.24,
// about two edges around the tube) keeps the inner equator at κmin ≈ −1.
TEST(NormalCycle, TorusAccuracyAndSigns) {
  const double R = 2.0, r = 1.0;
  const SurfaceMesh m = torus(R, r, 160, 80);
  const CurvatureResult c = normal_cycle_curvature(m, {.radius = 0.04});
  double emax = 0, emin = 0, eh = 0, inner = 0;
  std::size_t n_inner = 0;
  for (auto v : m.vertices()) {
    const auto i = v.idx();
    const Eigen::Vector3d p = test::point_of(m, i);
    const double th = std::atan2(p.z(), std::hypot(p.x(), p.y()) - R);
    const double k1 = 1.0 / r, k2 = std::cos(th) / (R + r * std::cos(th));
    emax += std::abs(c.kappa_max(i) - k1);
    emin += std::abs(c.kappa_min(i) - k2);
    eh += std::abs(c.mean(i) - 0.5 * (k1 + k2));
    if (std::abs(std::abs(th) - std::numbers::pi) < 1e-6) inner += c.kappa_min(i), ++n_inner;
  }
  const auto n = static_cast<double>(m.number_of_vertices());
  emax /= n, emin /= n, eh /= n, inner /= static_cast<double>(n_inner);
  std::cout << "[torus 160x80 p=0.04] mean err kmax = " << emax << ", kmin = " << emin << ", H = " << eh
            << ", inner-equator kmin = " << inner << " (" << n_inner << " vertices)\n";
  EXPECT_LT(emax, 0.08);
  EXPECT_LT(emin, 0.05);
  EXPECT_LT(eh, 0.04);
  ASSERT_EQ(n_inner, 160u);
  EXPECT_NEAR(inner, -1.0, 0.1);
}

TEST(NormalCycle, CylinderAwayFromRims) {
  const double height = 4.0;
  const SurfaceMesh m = cylinder(1.0, height, 96, 64);
  const double p = 0.05;  // bbox largest side 4 -> r = 0.2
  const CurvatureResult c = normal_cycle_curvature(m, {.radius = p});
  double emax = 0, emin = 0;
  std::size_t count = 0;
  for (auto v : m.vertices()) {
    const auto i = v.idx();
    if (std::abs(test::point_of(m, i).z()) > 0.5 * height - 2 * c.radius) continue;
    emax = std::max(emax, std::abs(c.kappa_max(i) - 1.0));
    emin = std::max(emin, std::abs(c.kappa_min(i)));
    ++count;
  }
  std::cout << "[cylinder 96x64 p=0.05] max |kmax-1| = " << emax << ", max |kmin| = " << emin << " over "
            << count << " interior vertices\n";
  EXPECT_GT(count, 1000u);
  EXPECT_LT(emax, 0.02);
  EXPECT_LT(emin, 0.02);
  // Principal directions: κmax around the axis, κmin along it.
  for (auto v : m.vertices()) {
    const auto i = v.idx();
    if (std::abs(test::point_of(m, i).z()) > 1.0) continue;
    EXPECT_GT(std::abs(c.dir_min(i, 2)), 0.99);
    EXPECT_LT(std::abs(c.dir_max(i, 2)), 0.1);
  }
}

TEST(NormalCycle, ScalingByPowersOfTen) {
  const SurfaceMesh base = test::sample_mesh("dino.off");
  ASSERT_GT(base.number_of_vertices(), 0u);
  for (const double p : {0.0, 0.03}) {
    const CurvatureResult ref = normal_cycle_curvature(base, {.radius = p});
    const double scale = ref.abs_max.maxCoeff();
    for (const int k : {-3, 2, 5}) {
      const double s = std::pow(10.0, k);
      const CurvatureResult c = normal_cycle_curvature(test::scaled(base, s), {.radius = p});
      double worst = 0.0;
      for (Eigen::Index i = 0; i < ref.kappa_max.size(); ++i)
        for (const auto f : {&CurvatureResult::kappa_max, &CurvatureResult::kappa_min}) {
          const double a = (c.*f)(i) * s, b = (ref.*f)(i);
          worst = std::max(worst, std::abs(a - b) / std::max(std::abs(b), 1e-3 * scale));
        }
      EXPECT_LT(worst, 1e-9) << "p = " << p << ", scale 1e" << k;
    }
  }
}

TEST(NormalCycle, ThreadsGiveBitIdenticalResults) {
  const SurfaceMesh m = test::sample_mesh("dino.off");
  ASSERT_GT(m.number_of_vertices(), 0u);
  for (const double p : {0.0, 0.05}) {
    const CurvatureResult one = normal_cycle_curvature(m, {.radius = p, .threads = 1});
    for (const unsigned t : {2u, 3u, 0u}) {
      const CurvatureResult many = normal_cycle_curvature(m, {.radius = p, .threads = t});
      EXPECT_TRUE(one.kappa_max == many.kappa_max) << t;
      EXPECT_TRUE(one.kappa_min == many.kappa_min) << t;
      EXPECT_TRUE(one.dir_max == many.dir_max) << t;
      EXPECT_TRUE(one.normal == many.normal) << t;
    }
  }
}

TEST(NormalCycle, WarnsOnSmallRadiusAndIsolatedVertices) {
  SurfaceMesh m = icosphere(3, 1.0);
  m.add_vertex(Point(5, 5, 5));  // isolated; bbox largest side becomes ~6
  const CurvatureResult c = normal_cycle_curvature(m, {.radius = 0.001});
  ASSERT_EQ(c.warnings.size(), 2u);
  EXPECT_NE(c.warnings[0].find("mean edge lengths"), std::string::npos);
  EXPECT_NE(c.warnings[1].find("1 vertices"), std::string::npos);
  EXPECT_EQ(c.kappa_max(m.number_of_vertices() - 1), 0.0);
  EXPECT_TRUE(c.kappa_max.allFinite());
}

TEST(NormalCycle, ClipsEdgesWhoseEndpointsAreOutside) {
  // A single tent: two long triangles hinged along x, the ball around the apex
  // vertex at the origin is crossed by the far edges (both ends outside).
  SurfaceMesh m;
  const double t = 0.3;
  auto a = m.add_vertex(Point(0, 0, 0));
  auto b = m.add_vertex(Point(1, 0, 0));
  auto c = m.add_vertex(Point(0.5, std::cos(t), -std::sin(t)));
  auto d = m.add_vertex(Point(0.5, -std::cos(t), -std::sin(t)));
  m.add_face(a, b, c);
  m.add_face(b, a, d);
  // Radius fraction 0.55 of the largest side (~1.9): ball of radius ~1.05 around a.
  const CurvatureResult res = normal_cycle_curvature(m, {.radius = 0.55});
  EXPECT_TRUE(res.kappa_max.allFinite());
  EXPECT_GT(res.kappa_max(0), 0.0);  // convex ridge along the hinge
  EXPECT_NEAR(res.kappa_min(0), 0.0, 1e-12);
}

TEST(NormalCycle, BadOptionsThrow) {
  const SurfaceMesh m = icosphere(1);
  EXPECT_THROW(normal_cycle_curvature(m, {.radius = -0.1}), mrf::Error);
  EXPECT_THROW(normal_cycle_curvature(m, {.radius = NAN}), mrf::Error);
  SurfaceMesh g = icosphere(1);
  g.remove_face(*g.faces().begin());
  EXPECT_THROW(normal_cycle_curvature(g, {}), mrf::Error);
}

TEST(BallClip, SmallTriangleFastPathMatchesGeneralFormula) {
  // Small triangles near the circle (the fast path) against the edge-by-edge
  // sector decomposition, in 2D.
  std::mt19937_64 rng(11);
  const double R = 1.0;
  int compared = 0;
  for (int it = 0; it < 20000; ++it) {
    const double ang = 6.283185307179586 * (0.5 + 0.5 * test::uniform_pm1(rng));
    const double rad = 1.0 + 0.3 * test::uniform_pm1(rng);
    Eigen::Vector2d c(rad * std::cos(ang), rad * std::sin(ang));
    Eigen::Vector2d p[3];
    for (auto& q : p) q = c + 0.3 * Eigen::Vector2d(test::uniform_pm1(rng), test::uniform_pm1(rng));
    const double orient = (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    if (orient < 0) std::swap(p[1], p[2]);
    if (std::abs(orient) < 1e-6) continue;
    const double general = std::abs(detail::origin_triangle_disc_area(p[0], p[1], R) +
                                    detail::origin_triangle_disc_area(p[1], p[2], R) +
                                    detail::origin_triangle_disc_area(p[2], p[0], R));
    EXPECT_NEAR(detail::small_triangle_disc_area(p, R), general, 1e-13) << it;
    ++compared;
  }
  EXPECT_GT(compared, 19000);
}
