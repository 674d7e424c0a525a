// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of mrf/mesh/element_attribute.hpp: face and edge attributes, and the
// per-face PLY properties read_mesh keeps for them.

#include <mrf/mesh/element_attribute.hpp>

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/vertex_attribute.hpp>

#include "io_test_util.hpp"

using namespace mrf::mesh;
using namespace mrf::mesh::io_test;

namespace {

using VI = SurfaceMesh::Vertex_index;

MeshInput input_of(SurfaceMesh mesh) {
  MeshInput in;
  in.mesh = std::move(mesh);
  in.path = "test.off";
  return in;
}

double triangle_area(const Point& a, const Point& b, const Point& c) {
  return std::sqrt(CGAL::cross_product(b - a, c - a).squared_length()) / 2;
}

TEST(ElementAttribute, BuiltinNames) {
  EXPECT_EQ(builtin_element_attributes(SiteKind::face), (std::vector<std::string>{"sdf", "sdf-cgal", "area"}));
  EXPECT_EQ(builtin_element_attributes(SiteKind::edge), (std::vector<std::string>{"dihedral", "length"}));
  EXPECT_EQ(builtin_element_attributes(SiteKind::vertex), builtin_vertex_attributes());
}

TEST(ElementAttribute, VertexSitesAreVertexAttribute) {
  const MeshInput in = input_of(test_sphere(1, 2.0));
  for (const char* spec : {"z", "xyz", "mean-curvature"})
    EXPECT_EQ(element_attribute(in, SiteKind::vertex, spec), vertex_attribute(in, spec)) << spec;
}

TEST(ElementAttribute, FaceAreaSumsToMeshArea) {
  const MeshInput in = input_of(test_sphere(2, 1.5));
  const Eigen::MatrixXd area = element_attribute(in, SiteKind::face, "area");
  ASSERT_EQ(area.rows(), 320);
  ASSERT_EQ(area.cols(), 1);
  double total = 0;
  for (const auto f : in.mesh.faces()) {
    std::vector<Point> p;
    for (const auto v : in.mesh.vertices_around_face(in.mesh.halfedge(f))) p.push_back(in.mesh.point(v));
    const double expected = triangle_area(p[0], p[1], p[2]);
    EXPECT_NEAR(area(f.idx(), 0), expected, 1e-14) << f;
    total += expected;
  }
  EXPECT_NEAR(area.sum(), total, 1e-12);
  // Inscribed in the sphere of radius 1.5, close to its area at this level.
  EXPECT_LT(area.sum(), 4 * M_PI * 1.5 * 1.5);
  EXPECT_GT(area.sum(), 0.97 * 4 * M_PI * 1.5 * 1.5);

  // Polygons: a unit square and a 2 x 1 planar but tilted rectangle.
  SurfaceMesh m;
  for (const auto& p : {Point(0, 0, 0), Point(1, 0, 0), Point(1, 1, 0), Point(0, 1, 0), Point(1, 0, 2),
                        Point(1, 1, 2)})
    m.add_vertex(p);
  m.add_face(VI(0), VI(1), VI(2), VI(3));
  m.add_face(std::vector<VI>{VI(1), VI(4), VI(5), VI(2)});
  const Eigen::MatrixXd quad = element_attribute(input_of(m), SiteKind::face, "area");
  EXPECT_DOUBLE_EQ(quad(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(quad(1, 0), 2.0);
}

TEST(ElementAttribute, FaceSdfIsNormalised) {
  const MeshInput in = read_mesh(data_file("elephant.off"));
  const Eigen::MatrixXd sdf = element_attribute(in, SiteKind::face, "sdf");
  ASSERT_EQ(sdf.rows(), static_cast<Eigen::Index>(in.mesh.number_of_faces()));
  ASSERT_EQ(sdf.cols(), 1);
  EXPECT_TRUE(sdf.allFinite());
  EXPECT_GE(sdf.minCoeff(), 0.0);
  EXPECT_LE(sdf.maxCoeff(), 1.0);
  // The postprocessing maps the range onto [0, 1] linearly.
  EXPECT_NEAR(sdf.minCoeff(), 0.0, 1e-12);
  EXPECT_NEAR(sdf.maxCoeff(), 1.0, 1e-12);
  // Not constant: an elephant has thin (legs, trunk) and thick (body) parts.
  EXPECT_GT((sdf.array() - sdf.mean()).square().mean(), 1e-3);
  // The same field as CGAL's sdf_values, up to the precision of the rays.
  const Eigen::MatrixXd cgal = element_attribute(in, SiteKind::face, "sdf-cgal");
  EXPECT_LT((sdf - cgal).cwiseAbs().maxCoeff(), 0.01);
}

TEST(ElementAttribute, FaceSdfNeedsTriangles) {
  const MeshInput quad = read_mesh(data_file("cube_quad.off"));
  ASSERT_GT(quad.mesh.number_of_faces(), 0u);
  const std::string message = error_of([&] { element_attribute(quad, SiteKind::face, "sdf"); });
  EXPECT_CONTAINS(message, "triangle mesh");
  EXPECT_CONTAINS(message, "face 0");
  EXPECT_CONTAINS(message, "cube_quad.off");
  SurfaceMesh points;
  points.add_vertex(Point(0, 0, 0));
  EXPECT_CONTAINS(error_of([&] { element_attribute(input_of(points), SiteKind::face, "sdf"); }), "no faces");
}

TEST(ElementAttribute, VertexSpecsAveragedOverFacesAndEdges) {
  const MeshInput in = read_mesh(data_file("dino.off"));
  const Eigen::MatrixXd z = element_attribute(in, SiteKind::face, "vertex:z");
  const Eigen::MatrixXd xyz = element_attribute(in, SiteKind::face, "vertex:xyz");
  ASSERT_EQ(z.rows(), static_cast<Eigen::Index>(in.mesh.number_of_faces()));
  ASSERT_EQ(xyz.cols(), 3);
  for (const auto f : in.mesh.faces()) {
    double sum = 0;
    int k = 0;
    for (const auto v : in.mesh.vertices_around_face(in.mesh.halfedge(f))) sum += in.mesh.point(v).z(), ++k;
    EXPECT_NEAR(z(f.idx(), 0), sum / k, 1e-12) << f;
    EXPECT_EQ(xyz(f.idx(), 2), z(f.idx(), 0));
  }
  const Eigen::MatrixXd curvature = vertex_attribute(in, "mean-curvature");
  const Eigen::MatrixXd edge_curvature = element_attribute(in, SiteKind::edge, "vertex:mean-curvature");
  const auto pairs = edge_vertex_pairs(in.mesh);
  ASSERT_EQ(edge_curvature.rows(), static_cast<Eigen::Index>(pairs.size()));
  for (std::size_t i = 0; i < pairs.size(); i += 97)
    EXPECT_NEAR(edge_curvature(i, 0), (curvature(pairs[i][0], 0) + curvature(pairs[i][1], 0)) / 2, 1e-12);
  // A vertex attribute error comes through.
  EXPECT_CONTAINS(error_of([&] { element_attribute(in, SiteKind::face, "vertex:nope"); }), "'nope'");
}

TEST(ElementAttribute, CubeDihedralAndLength) {
  const MeshInput in = read_mesh(data_file("cube.off"));  // 2 x 2 x 2, outward triangles
  ASSERT_EQ(in.mesh.number_of_edges(), 18u);
  const Eigen::MatrixXd dihedral = element_attribute(in, SiteKind::edge, "dihedral");
  const Eigen::MatrixXd length = element_attribute(in, SiteKind::edge, "length");
  ASSERT_EQ(dihedral.rows(), 18);
  int features = 0, diagonals = 0;
  for (int i = 0; i < 18; ++i) {
    if (std::abs(length(i, 0) - 2.0) < 1e-12) {
      EXPECT_NEAR(dihedral(i, 0), M_PI / 2, 1e-12) << i;  // convex
      ++features;
    } else {
      EXPECT_NEAR(length(i, 0), 2 * std::sqrt(2.0), 1e-12) << i;
      EXPECT_NEAR(dihedral(i, 0), 0.0, 1e-12) << i;  // flat face diagonal
      ++diagonals;
    }
  }
  EXPECT_EQ(features, 12);
  EXPECT_EQ(diagonals, 6);
}

TEST(ElementAttribute, DihedralSignAndBorder) {
  // Two triangles on the edge (0,0,0)-(1,0,0), normals pointing up (+z side).
  for (const double lift : {1.0, -1.0}) {
    SurfaceMesh m;
    const VI a = m.add_vertex(Point(0, 0, 0)), b = m.add_vertex(Point(1, 0, 0));
    const VI c = m.add_vertex(Point(0.5, -1, lift)), d = m.add_vertex(Point(0.5, 1, lift));
    m.add_face(a, c, b);
    m.add_face(a, b, d);
    const Eigen::MatrixXd dihedral = element_attribute(input_of(m), SiteKind::edge, "dihedral");
    // Edges: 01 (shared), 02, 03, 12, 13.
    ASSERT_EQ(dihedral.rows(), 5);
    // Wings up (lift 1): a valley, concave; wings down: a ridge, convex.
    EXPECT_NEAR(dihedral(0, 0), lift > 0 ? -M_PI / 2 : M_PI / 2, 1e-12) << lift;
    for (int i = 1; i < 5; ++i) EXPECT_EQ(dihedral(i, 0), 0.0) << "border edge " << i;
  }
}

TEST(ElementAttribute, TextFilesNeedOneRowPerElement) {
  TempDir dir;
  const MeshInput in = read_mesh(data_file("cube.off"));  // 12 faces, 18 edges
  std::string rows;
  for (int i = 0; i < 12; ++i) rows += std::to_string(i) + " " + std::to_string(2 * i) + "\n";
  const std::string faces = dir.write("faces.txt", rows);
  const Eigen::MatrixXd f = element_attribute(in, SiteKind::face, faces);
  ASSERT_EQ(f.rows(), 12);
  ASSERT_EQ(f.cols(), 2);
  EXPECT_EQ(f(11, 1), 22.0);
  const std::string face_error = error_of([&] { element_attribute(in, SiteKind::edge, faces); });
  EXPECT_CONTAINS(face_error, faces);
  EXPECT_CONTAINS(face_error, "expected 18");
  EXPECT_CONTAINS(face_error, "one per edge");
  const std::string edge_error = error_of([&] { element_attribute(in, SiteKind::face, dir.write("e.txt", "1\n2\n")); });
  EXPECT_CONTAINS(edge_error, "expected 12");
  EXPECT_CONTAINS(edge_error, "one per face");
}

TEST(ElementAttribute, UnknownSpecsAndPlyOnEdges) {
  const MeshInput in = read_mesh(data_file("cube.off"));
  const std::string face = error_of([&] { element_attribute(in, SiteKind::face, "dihedral"); });
  EXPECT_CONTAINS(face, "'dihedral'");
  EXPECT_CONTAINS(face, "sdf, sdf-cgal, area");
  const std::string edge = error_of([&] { element_attribute(in, SiteKind::edge, "area"); });
  EXPECT_CONTAINS(edge, "dihedral, length");
  EXPECT_CONTAINS(error_of([&] { element_attribute(in, SiteKind::edge, "ply:label"); }), "vertex and face sites");
  const std::string ply = error_of([&] { element_attribute(in, SiteKind::face, "ply:quality"); });
  EXPECT_CONTAINS(ply, "no per-face PLY property 'quality'");
  EXPECT_CONTAINS(ply, "available: none");
}

TEST(ElementAttribute, PlyFaceProperties) {
  TempDir dir;
  // Face 1 is degenerate and skipped: its values must not shift face 2's.
  const std::string path = dir.write(
      "f.ply",
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 3\nproperty uchar flag\nproperty list uchar int vertex_indices\nproperty double quality\n"
      "property list uchar float ignored\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
      "7 3 0 2 1 0.25 1 5\n8 3 0 0 1 0.5 0\n9 3 0 1 3 0.125 2 1 1\n");
  const MeshInput in = read_mesh(path);
  ASSERT_EQ(in.mesh.number_of_faces(), 2u);
  EXPECT_EQ(in.warnings.size(), 1u);
  EXPECT_EQ(ply_face_property_names(in.mesh), (std::vector<std::string>{"flag", "quality"}));
  EXPECT_TRUE(ply_vertex_property_names(in.mesh).empty());
  const Eigen::MatrixXd quality = element_attribute(in, SiteKind::face, "ply:quality");
  const Eigen::MatrixXd flag = element_attribute(in, SiteKind::face, "ply:flag");
  EXPECT_EQ(quality(0, 0), 0.25);
  EXPECT_EQ(quality(1, 0), 0.125);
  EXPECT_EQ(flag(0, 0), 7.0);
  EXPECT_EQ(flag(1, 0), 9.0);
  EXPECT_CONTAINS(error_of([&] { element_attribute(in, SiteKind::face, "ply:red"); }), "available: flag, quality");
}

}  // namespace
