// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "curvature_test_util.hpp"
#include "mrf/error.hpp"
#include "mrf/mesh/generate.hpp"
#include "mrf/mesh/jet_curvature.hpp"
#include "mrf/mesh/normal_cycle_curvature.hpp"

using namespace mrf::mesh;

TEST(JetCurvature, SphereWithinHalfPercent) {
  const SurfaceMesh m = icosphere(5, 1.0);
  const CurvatureResult c = jet_curvature(m, {});
  const auto n = static_cast<double>(m.number_of_vertices());
  const double emax = (c.kappa_max.array() - 1.0).abs().maxCoeff();
  const double emin = (c.kappa_min.array() - 1.0).abs().maxCoeff();
  std::cout << "[jet icosphere(5) 2-ring] max |kmax-1| = " << emax << ", max |kmin-1| = " << emin
            << ", mean |H-1| = " << (c.mean.array() - 1.0).abs().sum() / n << "\n";
  EXPECT_LT(emax, 0.005);
  EXPECT_LT(emin, 0.005);
  EXPECT_TRUE(c.warnings.empty());
  for (Eigen::Index i = 0; i < c.normal.rows(); i += 101)
    EXPECT_GT(c.normal.row(i).dot(test::point_of(m, static_cast<std::size_t>(i)).transpose()), 0.99);
}

TEST(JetCurvature, SphereRadiusScales) {
  const CurvatureResult c = jet_curvature(icosphere(5, 3.0), {});
  EXPECT_NEAR(c.mean.mean(), 1.0 / 3.0, 0.005 / 3.0);
}

TEST(JetCurvature, AgreesWithNormalCycleOnTorusIncludingSigns) {
  const SurfaceMesh m = torus(2.0, 1.0, 160, 80);
  const CurvatureResult jet = jet_curvature(m, {});
  const CurvatureResult nc = normal_cycle_curvature(m, {.radius = 0.04});
  const auto n = static_cast<double>(m.number_of_vertices());
  const double dmax = (jet.kappa_max - nc.kappa_max).cwiseAbs().sum() / n;
  const double dmin = (jet.kappa_min - nc.kappa_min).cwiseAbs().sum() / n;
  std::cout << "[torus jet vs normal cycle] mean |dkmax| = " << dmax << ", |dkmin| = " << dmin << "\n";
  EXPECT_LT(dmax, 0.03);
  EXPECT_LT(dmin, 0.03);
  // Inner equator saddle: κmin < 0 for both.
  for (auto v : m.vertices()) {
    const Eigen::Vector3d p = test::point_of(m, v.idx());
    if (std::hypot(p.x(), p.y()) < 1.0 + 1e-9) {
      EXPECT_LT(jet.kappa_min(v.idx()), -0.9);
      EXPECT_GT(jet.kappa_max(v.idx()), 0.9);
    }
  }
}

TEST(JetCurvature, BallNeighbourhoodAndScaling) {
  const SurfaceMesh base = icosphere(4, 1.0);
  const CurvatureResult a = jet_curvature(base, {.radius = 0.06});
  const CurvatureResult b = jet_curvature(test::scaled(base, 1000.0), {.radius = 0.06});
  EXPECT_NEAR(a.mean.mean(), 1.0, 0.01);
  EXPECT_LT((a.kappa_max - 1000.0 * b.kappa_max).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(JetCurvature, ThreadsGiveBitIdenticalResults) {
  const SurfaceMesh m = test::sample_mesh("dino.off");
  ASSERT_GT(m.number_of_vertices(), 0u);
  const CurvatureResult one = jet_curvature(m, {.threads = 1});
  const CurvatureResult two = jet_curvature(m, {.threads = 2});
  const CurvatureResult three = jet_curvature(m, {.threads = 3});
  EXPECT_TRUE(one.kappa_max == two.kappa_max && one.kappa_min == two.kappa_min);
  EXPECT_TRUE(one.kappa_max == three.kappa_max && one.dir_max == three.dir_max);
}

TEST(JetCurvature, TooFewPointsAndBadOptions) {
  SurfaceMesh m;  // a single triangle: 3 points < 6
  m.add_face(m.add_vertex(Point(0, 0, 0)), m.add_vertex(Point(1, 0, 0)), m.add_vertex(Point(0, 1, 0)));
  const CurvatureResult c = jet_curvature(m, {});
  EXPECT_EQ(c.kappa_max.size(), 3);
  EXPECT_EQ(c.warnings.size(), 1u);
  EXPECT_THROW(jet_curvature(m, {.rings = 0}), mrf::Error);
  EXPECT_THROW(jet_curvature(m, {.degree = 1}), mrf::Error);
  EXPECT_THROW(jet_curvature(m, {.radius = -1.0}), mrf::Error);
}
