// SPDX-License-Identifier: GPL-3.0-or-later
// mrf::mesh::segment on a generated dumbbell whose three parts are known.

#include <map>
#include <utility>

#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <gtest/gtest.h>

#include <mrf/error.hpp>
#include <mrf/mesh/generate.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/segment.hpp>

#include "dumbbell_off.hpp"
#include "temp_dir.hpp"

namespace {

// Rand-index error of two segmentations (pairs counted directly: the meshes are small).
template <typename A, typename B>
double rand_index_error(const std::vector<A>& a, const std::vector<B>& b) {
  double disagree = 0, all = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = i + 1; j < a.size(); ++j) {
      disagree += (a[i] == a[j]) != (b[i] == b[j]);
      ++all;
    }
  return disagree / all;
}

struct SegmentTest : ::testing::Test {
  mrf::test::TempDir dir;
  mrf::test::Dumbbell dumbbell = mrf::test::dumbbell_off();
  mrf::mesh::MeshInput input = mrf::mesh::read_mesh(dir.write("dumbbell.off", dumbbell.off));
};

}  // namespace

TEST_F(SegmentTest, GeneratedDumbbellIsClosedAndOutward) {
  ASSERT_TRUE(CGAL::is_closed(input.mesh));
  EXPECT_TRUE(CGAL::Polygon_mesh_processing::is_outward_oriented(input.mesh));
  ASSERT_EQ(dumbbell.part.size(), input.mesh.number_of_faces());
}

TEST_F(SegmentTest, ThreePartsAreTheBallsAndTheNeck) {
  mrf::mesh::SegmentOptions options;
  options.parts = 3;
  const mrf::mesh::SegmentResult r = mrf::mesh::segment(input, options);
  ASSERT_EQ(r.count(), 3u);
  ASSERT_EQ(r.segments.size(), input.mesh.number_of_faces());
  EXPECT_LT(rand_index_error(r.segments, dumbbell.part), 0.05);
  // Sizes count the faces of each id.
  std::vector<std::size_t> sizes(r.count(), 0);
  for (const std::uint32_t s : r.segments) ++sizes.at(s);
  EXPECT_EQ(sizes, r.sizes);
  EXPECT_GE(r.regions, 3u);
  EXPECT_EQ(r.labels, options.labels);
}

TEST_F(SegmentTest, AutoFindsTheParts) {
  const mrf::mesh::SegmentResult r = mrf::mesh::segment(input);
  EXPECT_GE(r.count(), 3u);
  EXPECT_LE(r.count(), 5u);
  EXPECT_LT(rand_index_error(r.segments, dumbbell.part), 0.1);
}

TEST_F(SegmentTest, IdsAreNumberedByTheirLowestFace) {
  for (const std::size_t parts : {1u, 2u, 3u, 0u}) {
    mrf::mesh::SegmentOptions options;
    options.parts = parts;
    const mrf::mesh::SegmentResult r = mrf::mesh::segment(input, options);
    if (parts) EXPECT_EQ(r.count(), parts);
    std::uint32_t next = 0;  // the next id not seen yet
    for (const std::uint32_t s : r.segments) {
      ASSERT_LE(s, next) << "parts " << parts;
      if (s == next) ++next;
    }
    EXPECT_EQ(next, r.count());
  }
}

TEST_F(SegmentTest, GivenAttributeGivesTheSameParts) {
  // A field that is 0 on the ball at z < 0 and 1 elsewhere: two parts, cut at the crease.
  Eigen::MatrixXd y(static_cast<Eigen::Index>(dumbbell.part.size()), 1);
  for (std::size_t f = 0; f < dumbbell.part.size(); ++f) y(static_cast<Eigen::Index>(f), 0) = dumbbell.part[f] == 0;
  mrf::mesh::SegmentOptions options;
  options.attribute = "given";
  options.labels = 2;
  options.parts = 2;
  const mrf::mesh::SegmentResult r = mrf::mesh::segment(input, y, options);
  std::vector<int> truth(dumbbell.part.size());
  for (std::size_t f = 0; f < truth.size(); ++f) truth[f] = dumbbell.part[f] == 0;
  EXPECT_EQ(rand_index_error(r.segments, truth), 0.0);
  EXPECT_EQ(r.seconds.attribute, 0.0);
}

// The L-shaped prism with a given two-valued field, segmented with two labels.
std::size_t l_prism_parts(bool (*one)(const mrf::mesh::Point&), double smooth_boundary) {
  mrf::mesh::MeshInput prism;
  prism.mesh = mrf::mesh::l_prism(4);
  Eigen::MatrixXd y(static_cast<Eigen::Index>(prism.mesh.number_of_faces()), 1);
  for (const auto f : prism.mesh.faces()) {
    const auto h = prism.mesh.halfedge(f);  // a triangle's centroid
    y(f.idx(), 0) = one(CGAL::centroid(prism.mesh.point(prism.mesh.source(h)), prism.mesh.point(prism.mesh.target(h)),
                                       prism.mesh.point(prism.mesh.target(prism.mesh.next(h)))));
  }
  mrf::mesh::SegmentOptions options;
  options.attribute = "given";
  options.labels = 2;
  options.smooth_boundary = smooth_boundary;
  return mrf::mesh::segment(prism, y, options).count();
}

TEST(SegmentSmoothBoundary, PartsMeetingAcrossFlatFacesAreOnePart) {
  // The field changes at x = 1/2, across flat faces only: no crease to cut along.
  const auto split = [](const mrf::mesh::Point& p) { return p.x() < 0.5; };
  EXPECT_EQ(l_prism_parts(split, 0.9), 1u);
  EXPECT_EQ(l_prism_parts(split, 1.0), 2u);  // 1 = never merged for smoothness
}

TEST(SegmentSmoothBoundary, PartsMeetingAlongSharpEdgesStayApart) {
  // The field is 1 on the top face z = 1, bounded by convex right angles.
  const auto top = [](const mrf::mesh::Point& p) { return p.z() > 1 - 1e-9; };
  EXPECT_EQ(l_prism_parts(top, 0.9), 2u);
}

TEST_F(SegmentTest, BadOptionsThrow) {
  const Eigen::MatrixXd y = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(input.mesh.number_of_faces()), 1);
  const auto fails = [&](auto change) {
    mrf::mesh::SegmentOptions options;
    change(options);
    EXPECT_THROW(mrf::mesh::segment(input, y, options), mrf::Error);
  };
  fails([](auto& o) { o.min_part = 1.0; });
  fails([](auto& o) { o.min_part = -0.1; });
  fails([](auto& o) { o.boundary_price = -1; });
  fails([](auto& o) { o.concave_angle = 0; });
  fails([](auto& o) { o.smooth_boundary = 0; });
  fails([](auto& o) { o.smooth_boundary = 1.5; });
  fails([](auto& o) { o.log_normalisation = -1; });
  fails([](auto& o) { o.labels = 0; });
  EXPECT_THROW(mrf::mesh::segment(input, Eigen::MatrixXd::Zero(3, 1)), mrf::Error);
  mrf::mesh::MeshInput empty;
  EXPECT_THROW(mrf::mesh::segment(empty, y), mrf::Error);
}
