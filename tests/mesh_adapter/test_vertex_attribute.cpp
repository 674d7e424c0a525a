// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of mrf/mesh/vertex_attribute.hpp and dihedral_mean_curvature.hpp.

#include <mrf/mesh/vertex_attribute.hpp>

#include <cmath>

#include <gtest/gtest.h>

#include <mrf/mesh/dihedral_mean_curvature.hpp>

#include "io_test_util.hpp"

using namespace mrf::mesh;
using namespace mrf::mesh::io_test;

namespace {

using VI = SurfaceMesh::Vertex_index;

MeshInput as_input(SurfaceMesh mesh, const std::string& path = "generated") {
  MeshInput in;
  in.mesh = std::move(mesh);
  in.path = path;
  return in;
}

MeshInput triangle_with_isolated_vertex() {
  SurfaceMesh m;
  const VI a = m.add_vertex(Point(0, 0, 0)), b = m.add_vertex(Point(1, 2, 3)), c = m.add_vertex(Point(-4, 5, 0.5));
  m.add_vertex(Point(7, 8, 9));
  m.add_face(a, b, c);
  return as_input(std::move(m));
}

// The same mesh with every face's vertex order reversed.
SurfaceMesh reversed(const SurfaceMesh& mesh) {
  SurfaceMesh out;
  for (const auto v : mesh.vertices()) out.add_vertex(mesh.point(v));
  for (const auto f : mesh.faces()) {
    std::vector<VI> corners;
    for (const auto v : mesh.vertices_around_face(mesh.halfedge(f))) corners.insert(corners.begin(), v);
    if (out.add_face(corners) == SurfaceMesh::null_face()) throw std::runtime_error("reversed: add_face");
  }
  return out;
}

TEST(VertexAttribute, Coordinates) {
  const MeshInput in = triangle_with_isolated_vertex();
  const Eigen::MatrixXd xyz = vertex_attribute(in, "xyz");
  ASSERT_EQ(xyz.rows(), 4);
  ASSERT_EQ(xyz.cols(), 3);
  EXPECT_EQ(xyz(1, 0), 1);
  EXPECT_EQ(xyz(2, 2), 0.5);
  EXPECT_EQ(xyz(3, 1), 8);
  const Eigen::MatrixXd y = vertex_attribute(in, "y");
  ASSERT_EQ(y.cols(), 1);
  EXPECT_EQ(y(2, 0), 5);
  EXPECT_EQ(vertex_attribute(in, "x")(3, 0), 7);
  EXPECT_EQ(vertex_attribute(in, "z")(1, 0), 3);
  const auto& names = builtin_vertex_attributes();
  for (const char* name : {"mean-curvature", "x", "y", "z", "xyz"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
}

TEST(VertexAttribute, TextFileWithCommasTabsAndComments) {
  TempDir dir;
  const MeshInput in = triangle_with_isolated_vertex();
  const std::string path = dir.write("attr.csv", "# a, b\n1,2\n3\t4\n\n# gap\n5 , 6\r\n7 8\n");
  const Eigen::MatrixXd a = vertex_attribute(in, path);
  ASSERT_EQ(a.rows(), 4);
  ASSERT_EQ(a.cols(), 2);
  EXPECT_EQ(a(1, 1), 4);
  EXPECT_EQ(a(3, 0), 7);
  const std::string short_file = dir.write("short.txt", "1\n2\n3\n");
  EXPECT_EQ(error_of([&] { vertex_attribute(in, short_file); }),
            short_file + ": 3 rows, expected 4 (one per vertex)");
  const std::string nan_file = dir.write("nan.txt", "1\n2\nnan\n4\n");
  EXPECT_CONTAINS(error_of([&] { vertex_attribute(in, nan_file); }), nan_file + ":3: NaN");
}

TEST(VertexAttribute, UnknownSpecListsBuiltins) {
  const MeshInput in = triangle_with_isolated_vertex();
  const std::string msg = error_of([&] { vertex_attribute(in, "foo"); });
  EXPECT_CONTAINS(msg, "attribute 'foo': no such file or built-in (built-ins: curvature[:MEASURE[:P]], "
                       "curvature-jet[:MEASURE[:P]], roughness[::P], mean-curvature, x, y, z, xyz, ply:NAME)");
}

std::string quality_ply(bool binary, const char* type) {
  const std::string t = type;
  Bytes b;
  b.text(std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
         " 1.0\ncomment MeshLab-style quality\nelement vertex 4\n"
         "property float x\nproperty float y\nproperty float z\n"
         "property " + t + " quality\n"
         "element face 2\nproperty list uchar int vertex_indices\nend_header\n");
  const float xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const int quality[4] = {3, 0, 250, 17};
  for (int v = 0; v < 4; ++v) {
    if (binary) {
      b.put(xyz[v][0]).put(xyz[v][1]).put(xyz[v][2]);
      if (t == "float") b.put(float(quality[v]) + 0.5f);
      else if (t == "double") b.put(double(quality[v]) + 0.5);
      else if (t == "int") b.put<std::int32_t>(-quality[v]);
      else b.put<std::uint8_t>(static_cast<std::uint8_t>(quality[v]));
    } else {
      b.text(std::to_string(xyz[v][0]) + " " + std::to_string(xyz[v][1]) + " " + std::to_string(xyz[v][2]) + " ");
      if (t == "float" || t == "double") b.text(std::to_string(quality[v]) + ".5\n");
      else if (t == "int") b.text(std::to_string(-quality[v]) + "\n");
      else b.text(std::to_string(quality[v]) + "\n");
    }
  }
  if (binary)
    for (const std::array<int, 3>& f : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}})
      b.put<std::uint8_t>(3).put<std::int32_t>(f[0]).put<std::int32_t>(f[1]).put<std::int32_t>(f[2]);
  else
    b.text("3 0 1 2\n3 0 2 3\n");
  return b.str();
}

TEST(VertexAttribute, PlyQualityAsciiAndBinaryAllTypes) {
  TempDir dir;
  const int quality[4] = {3, 0, 250, 17};
  for (bool binary : {false, true})
    for (const char* type : {"float", "double", "int", "uchar"}) {
      const std::string path = dir.write("q.ply", quality_ply(binary, type));
      const MeshInput in = read_mesh(path);
      ASSERT_EQ(in.mesh.number_of_faces(), 2u);
      const Eigen::MatrixXd q = vertex_attribute(in, "ply:quality");
      ASSERT_EQ(q.rows(), 4);
      ASSERT_EQ(q.cols(), 1);
      for (int v = 0; v < 4; ++v) {
        const std::string t = type;
        const double expected = (t == "float" || t == "double") ? quality[v] + 0.5
                                : t == "int"                    ? -quality[v]
                                                                : quality[v];
        EXPECT_EQ(q(v, 0), expected) << (binary ? "binary " : "ascii ") << type << " vertex " << v;
      }
    }
}

TEST(VertexAttribute, MissingPlyPropertyListsAvailableOnes) {
  TempDir dir;
  const std::string path = dir.write("q.ply", quality_ply(false, "float"));
  const MeshInput in = read_mesh(path);
  EXPECT_EQ(error_of([&] { vertex_attribute(in, "ply:curvature"); }),
            "attribute 'ply:curvature': " + path +
                " has no per-vertex PLY property 'curvature' (available: quality)");
  const MeshInput off = triangle_with_isolated_vertex();
  EXPECT_CONTAINS(error_of([&] { vertex_attribute(off, "ply:quality"); }), "(available: none)");
}

TEST(VertexAttribute, MeanCurvatureOfSphereIsOneOverRadius) {
  const double R = 2.0;
  const MeshInput in = as_input(test_sphere(3, R));  // 642 vertices
  const Eigen::MatrixXd h = vertex_attribute(in, "mean-curvature");
  ASSERT_EQ(h.rows(), static_cast<Eigen::Index>(in.mesh.number_of_vertices()));
  ASSERT_EQ(h.cols(), 1);
  // The 1-ring estimate is accurate where the mesh is regular (valence 6); at
  // the 12 valence-5 vertices of the icosahedron it is 15% high.
  int irregular = 0;
  for (const auto v : in.mesh.vertices()) {
    const double tolerance = in.mesh.degree(v) == 6 ? 0.05 : (++irregular, 0.2);
    EXPECT_NEAR(h(v.idx(), 0), 1 / R, tolerance / R) << "vertex " << v << " of valence " << in.mesh.degree(v);
  }
  EXPECT_EQ(irregular, 12);
  EXPECT_NEAR(h.mean(), 1 / R, 0.01 / R);
}

TEST(VertexAttribute, MeanCurvatureScalesAndFlipsWithOrientation) {
  const SurfaceMesh sphere = test_sphere(2, 1.0);
  const Eigen::VectorXd h1 = dihedral_mean_curvature(sphere);
  const Eigen::VectorXd h5 = dihedral_mean_curvature(test_sphere(2, 5.0));
  EXPECT_LT((h1 - 5 * h5).cwiseAbs().maxCoeff(), 1e-9);  // H scales as 1/length
  const Eigen::VectorXd flipped = dihedral_mean_curvature(reversed(sphere));
  EXPECT_LT((h1 + flipped).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(flipped.maxCoeff(), 0.0);
}

TEST(VertexAttribute, MeanCurvatureOfFlatAndIsolatedIsZero) {
  // A flat 3 x 3 grid of quads, with an isolated vertex.
  SurfaceMesh m;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) m.add_vertex(Point(i, j * 0.5, 0));
  const VI lonely = m.add_vertex(Point(5, 5, 5));
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      m.add_face(VI(j * 4 + i), VI(j * 4 + i + 1), VI(j * 4 + i + 5), VI(j * 4 + i + 4));
  const Eigen::VectorXd h = dihedral_mean_curvature(m);
  EXPECT_EQ(h.size(), 17);
  EXPECT_EQ(h.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(h[lonely.idx()], 0.0);
}

TEST(VertexAttribute, MeanCurvatureOfCubeEdge) {
  // Unit cube as 6 quads, outward: at a corner three edges of length 1 with
  // beta = pi/2 each, and three quarter-faces of area: H = 3 (pi/2) / (4 * 3/4).
  SurfaceMesh m;
  for (int k = 0; k < 8; ++k) m.add_vertex(Point(k & 1, (k >> 1) & 1, (k >> 2) & 1));
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) ASSERT_NE(m.add_face(VI(q[0]), VI(q[1]), VI(q[2]), VI(q[3])), SurfaceMesh::null_face());
  const Eigen::VectorXd h = dihedral_mean_curvature(m);
  for (int v = 0; v < 8; ++v) EXPECT_NEAR(h[v], 3 * (M_PI / 2) / (4 * 0.75), 1e-12) << v;
}

}  // namespace
