// SPDX-License-Identifier: GPL-3.0-or-later
// mrf::mesh::shape_diameter: thickness of shapes whose thickness is known,
// agreement with CGAL::sdf_values, thread-count independence, bad input.

#include <mrf/mesh/shape_diameter.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <boost/property_map/property_map.hpp>

#include <CGAL/mesh_segmentation.h>
#include <gtest/gtest.h>

#include <mrf/error.hpp>
#include <mrf/mesh/generate.hpp>

namespace {

using mrf::mesh::ShapeDiameterOptions;
using mrf::mesh::SurfaceMesh;

// Raw values (no postprocessing) with a narrow cone: every ray runs along the
// inward normal, so a face's value is the thickness of the shape there.
std::vector<double> along_normal(const SurfaceMesh& mesh) {
  ShapeDiameterOptions o;
  o.cone_angle = 1e-3;
  o.postprocess = false;
  return mrf::mesh::shape_diameter(mesh, o).values;
}

mrf::mesh::Vector face_normal(const SurfaceMesh& m, SurfaceMesh::Face_index f) {
  const auto h = m.halfedge(f);
  const auto& a = m.point(m.source(h));
  return CGAL::cross_product(m.point(m.target(h)) - a, m.point(m.target(m.next(h))) - a);
}

}  // namespace

TEST(ShapeDiameter, SlabGivesItsThickness) {
  // The L-shaped prism is 1 thick along z: its top and bottom faces see 1.
  const SurfaceMesh m = mrf::mesh::l_prism(4);
  const std::vector<double> v = along_normal(m);
  int checked = 0;
  for (const auto f : m.faces()) {
    const auto n = face_normal(m, f);
    if (std::abs(n.z()) < 0.999 * std::sqrt(n.squared_length())) continue;
    EXPECT_NEAR(v[f.idx()], 1.0, 1e-5) << "face " << f.idx();
    ++checked;
  }
  EXPECT_EQ(checked, 2 * (2 * 3 * 16));  // top and bottom: 3 unit squares of 16 cells, 2 triangles each
}

TEST(ShapeDiameter, SphereGivesItsDiameter) {
  const double R = 2.0;
  const SurfaceMesh m = mrf::mesh::icosphere(4, R);
  for (const double v : along_normal(m)) EXPECT_NEAR(v, 2 * R, 0.01 * 2 * R);
  // The whole cone sees chords 2R cos θ for θ up to 60°: shorter, but the
  // same for every face.
  ShapeDiameterOptions o;
  o.postprocess = false;
  const std::vector<double> cone = mrf::mesh::shape_diameter(m, o).values;
  const auto [lo, hi] = std::minmax_element(cone.begin(), cone.end());
  EXPECT_GT(*lo, 0.6 * 2 * R);
  EXPECT_LT(*hi, 2 * R);
  EXPECT_LT(*hi - *lo, 0.02 * 2 * R);
}

TEST(ShapeDiameter, LongCylinderGivesItsDiameterAwayFromItsEnds) {
  const double R = 0.5;
  const SurfaceMesh m = mrf::mesh::cylinder(R, 10.0, 64, 80);  // open: rays run out of its ends
  const std::vector<double> v = along_normal(m);
  for (const auto f : m.faces()) {
    double z = 0;
    for (const auto u : m.vertices_around_face(m.halfedge(f))) z += m.point(u).z() / 3;
    if (std::abs(z) < 4) EXPECT_NEAR(v[f.idx()], 2 * R, 0.01 * 2 * R) << "face " << f.idx();
  }
}

TEST(ShapeDiameter, AgreesWithCgalsSdfValues) {
  const SurfaceMesh m = mrf::mesh::dumbbell(1.0, 0.4, 1.5, 48, 24);
  // Raw: the same rays, cast in float by Embree and in double by CGAL.
  ShapeDiameterOptions o;
  o.postprocess = false;
  const std::vector<double> ours = mrf::mesh::shape_diameter(m, o).values;
  std::vector<double> cgal(m.number_of_faces());
  const auto map = boost::make_iterator_property_map(cgal.begin(), get(boost::face_index, m));
  CGAL::sdf_values(m, map, 2 * CGAL_PI / 3, 25, false);
  std::size_t close = 0;
  for (std::size_t f = 0; f < ours.size(); ++f) close += std::abs(ours[f] - cgal[f]) <= 1e-4 * std::abs(cgal[f]);
  EXPECT_GE(close, ours.size() * 99 / 100);
  // Postprocessed: the same smoothing and normalisation.
  const std::vector<double> smoothed = mrf::mesh::shape_diameter(m).values;
  CGAL::sdf_values(m, map);
  double worst = 0;
  for (std::size_t f = 0; f < ours.size(); ++f) worst = std::max(worst, std::abs(smoothed[f] - cgal[f]));
  EXPECT_LT(worst, 0.01);
  EXPECT_EQ(*std::min_element(smoothed.begin(), smoothed.end()), 0.0);
  EXPECT_EQ(*std::max_element(smoothed.begin(), smoothed.end()), 1.0);
}

TEST(ShapeDiameter, SameValuesOnAnyThreadCount) {
  const SurfaceMesh m = mrf::mesh::dumbbell(1.0, 0.4, 1.5, 32, 16);
  ShapeDiameterOptions o;
  o.threads = 1;
  const std::vector<double> one = mrf::mesh::shape_diameter(m, o).values;
  for (const unsigned t : {2u, 3u, 7u}) {
    o.threads = t;
    EXPECT_EQ(mrf::mesh::shape_diameter(m, o).values, one) << t << " threads";
  }
}

TEST(ShapeDiameter, FaceOrderOnlyPermutesTheValues) {
  // The rays run in an order of their own (by position); a face's value must
  // not depend on where the face is in the file.
  const SurfaceMesh m = mrf::mesh::dumbbell(1.0, 0.4, 1.5, 32, 16);
  std::vector<SurfaceMesh::Face_index> faces(m.faces().begin(), m.faces().end());
  std::vector<std::size_t> order(faces.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = (i * 7919) % order.size();  // 7919 is prime
  ASSERT_NE(faces.size() % 7919, 0u);
  SurfaceMesh shuffled;
  for (const auto v : m.vertices()) shuffled.add_vertex(m.point(v));
  for (const std::size_t i : order) {
    std::vector<SurfaceMesh::Vertex_index> corners;
    for (const auto v : m.vertices_around_face(m.halfedge(faces[i]))) corners.push_back(v);
    ASSERT_NE(shuffled.add_face(corners), SurfaceMesh::null_face());
  }
  for (const bool postprocess : {false, true}) {
    ShapeDiameterOptions o;
    o.postprocess = postprocess;
    const std::vector<double> a = mrf::mesh::shape_diameter(m, o).values;
    const std::vector<double> b = mrf::mesh::shape_diameter(shuffled, o).values;
    for (std::size_t j = 0; j < order.size(); ++j) ASSERT_EQ(b[j], a[order[j]]) << "face " << j;
  }
}

TEST(ShapeDiameter, CountsWhatItCouldNotMeasure) {
  // An open cylinder seen with the whole cone: rays near its ends run out.
  const SurfaceMesh m = mrf::mesh::cylinder(0.5, 1.0, 32, 8);
  ShapeDiameterOptions o;
  o.postprocess = false;
  const mrf::mesh::ShapeDiameterResult r = mrf::mesh::shape_diameter(m, o);
  EXPECT_EQ(r.rays_cast, 25 * m.number_of_faces());
  EXPECT_LT(r.rays_counted, r.rays_cast);
  EXPECT_EQ(r.degenerate_faces, 0u);
}

TEST(ShapeDiameter, BadInputThrows) {
  const SurfaceMesh sphere = mrf::mesh::icosphere(1);
  const auto fails = [&](auto change) {
    ShapeDiameterOptions o;
    change(o);
    EXPECT_THROW(mrf::mesh::shape_diameter(sphere, o), mrf::Error);
  };
  fails([](auto& o) { o.rays = 0; });
  fails([](auto& o) { o.rays = 5000; });
  fails([](auto& o) { o.cone_angle = 0; });
  fails([](auto& o) { o.cone_angle = 4; });
  fails([](auto& o) { o.outlier_mads = 0; });
  fails([](auto& o) { o.max_window = 0; });
  EXPECT_THROW(mrf::mesh::shape_diameter(SurfaceMesh{}), mrf::Error);
  // A lone triangle: no ray meets anything.
  SurfaceMesh lone;
  lone.add_face(lone.add_vertex({0, 0, 0}), lone.add_vertex({1, 0, 0}), lone.add_vertex({0, 1, 0}));
  EXPECT_THROW(mrf::mesh::shape_diameter(lone), mrf::Error);
  // A quad.
  SurfaceMesh quad;
  quad.add_face(quad.add_vertex({0, 0, 0}), quad.add_vertex({1, 0, 0}), quad.add_vertex({1, 1, 0}),
                quad.add_vertex({0, 1, 0}));
  EXPECT_THROW(mrf::mesh::shape_diameter(quad), mrf::Error);
}
