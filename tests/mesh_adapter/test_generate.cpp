// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>

#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <gtest/gtest.h>

#include "curvature_test_util.hpp"
#include "mrf/error.hpp"
#include "mrf/mesh/generate.hpp"

namespace PMP = CGAL::Polygon_mesh_processing;
using namespace mrf::mesh;

TEST(Generate, IcosphereCountsRadiusAndOrientation) {
  const SurfaceMesh m = icosphere(3, 2.0);
  EXPECT_EQ(m.number_of_vertices(), 10u * 64 + 2);
  EXPECT_EQ(m.number_of_faces(), 20u * 64);
  EXPECT_TRUE(CGAL::is_closed(m));
  for (auto v : m.vertices()) EXPECT_NEAR(test::point_of(m, v.idx()).norm(), 2.0, 1e-12);
  EXPECT_TRUE(PMP::is_outward_oriented(m));
  EXPECT_GT(PMP::volume(m), 0.0);
}

TEST(Generate, TorusIsClosedAndOutward) {
  const SurfaceMesh m = torus(2.0, 1.0, 24, 12);
  EXPECT_EQ(m.number_of_vertices(), 24u * 12);
  EXPECT_EQ(m.number_of_faces(), 2u * 24 * 12);
  EXPECT_TRUE(CGAL::is_closed(m));
  EXPECT_GT(PMP::volume(m), 0.0);  // outward faces give a positive signed volume
  EXPECT_NEAR(PMP::volume(m), 2 * M_PI * M_PI * 2.0, 3.0);  // inscribed polyhedron: a bit less
}

TEST(Generate, CylinderIsOpenAndOutward) {
  const SurfaceMesh m = cylinder(1.0, 3.0, 32, 10);
  EXPECT_EQ(m.number_of_vertices(), 32u * 11);
  EXPECT_FALSE(CGAL::is_closed(m));
  // Outward: the normal of every face points away from the axis.
  for (auto f : m.faces()) {
    const auto n = PMP::compute_face_normal(f, m);
    const auto h = m.halfedge(f);
    const auto& p = m.point(m.target(h));
    EXPECT_GT(n.x() * p.x() + n.y() * p.y(), 0.0);
  }
}

TEST(Generate, LoopSubdivisionMultipliesFaces) {
  const SurfaceMesh m = loop_subdivide(icosphere(1), 2);
  EXPECT_EQ(m.number_of_faces(), 80u * 16);
  EXPECT_TRUE(CGAL::is_closed(m));
  EXPECT_THROW(loop_subdivide(icosphere(0), -1), mrf::Error);
}

TEST(Generate, BadArgumentsThrow) {
  EXPECT_THROW(icosphere(-1), mrf::Error);
  EXPECT_THROW(icosphere(2, 0.0), mrf::Error);
  EXPECT_THROW(torus(1.0, 2.0, 10, 10), mrf::Error);
  EXPECT_THROW(torus(2.0, 1.0, 2, 10), mrf::Error);
  EXPECT_THROW(cylinder(1.0, -1.0, 10, 2), mrf::Error);
}

TEST(Generate, DumbbellIsClosedOutwardWithItsNeckOnTheCreases) {
  const double R = 1.0, r = 0.4, neck = 1.0;
  const SurfaceMesh m = dumbbell(R, r, neck, 24, 10);
  EXPECT_TRUE(CGAL::is_closed(m));
  EXPECT_TRUE(PMP::is_outward_oriented(m));
  // Two balls and a cylinder, less what a polyhedron inscribed in them misses.
  const double h = std::sqrt(R * R - r * r);
  const double cap = M_PI * (R - h) * (R - h) * (2 * R + h) / 3;  // the part of a ball beyond its crease plane
  const double exact = 2 * (4 * M_PI / 3 - cap) + M_PI * r * r * neck;
  EXPECT_LT(PMP::volume(m), exact);
  EXPECT_GT(PMP::volume(m), 0.95 * exact);
  // Every vertex with |z| <= neck/2 is on the neck's radius; the rings z = ±neck/2 exist.
  int on_creases = 0;
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    const double rho = std::hypot(p.x(), p.y());
    if (std::abs(p.z()) <= neck / 2 + 1e-12) EXPECT_NEAR(rho, r, 1e-12);
    if (std::abs(std::abs(p.z()) - neck / 2) < 1e-12) ++on_creases;
    // and the balls' vertices on their spheres
    if (std::abs(p.z()) > neck / 2 + 1e-12) EXPECT_NEAR(std::hypot(rho, std::abs(p.z()) - neck / 2 - h), R, 1e-12);
  }
  EXPECT_EQ(on_creases, 2 * 24);
  EXPECT_THROW(dumbbell(0.4, 0.4, 1.0, 24, 10), mrf::Error);
  EXPECT_THROW(dumbbell(1.0, 0.4, 0.0, 24, 10), mrf::Error);
  EXPECT_THROW(dumbbell(1.0, 0.4, 1.0, 2, 10), mrf::Error);
}

TEST(Generate, LPrismCountsAreaVolumeAndOrientation) {
  for (int n : {1, 3}) {
    const SurfaceMesh m = l_prism(n);
    EXPECT_EQ(m.number_of_faces(), 28u * n * n);
    EXPECT_EQ(m.number_of_vertices(), 14u * n * n + 2);
    EXPECT_TRUE(CGAL::is_closed(m));
    EXPECT_TRUE(PMP::is_outward_oriented(m));
    EXPECT_NEAR(PMP::volume(m), 3.0, 1e-12);
    EXPECT_NEAR(PMP::area(m), 14.0, 1e-12);
  }
  EXPECT_THROW(l_prism(0), mrf::Error);
}
