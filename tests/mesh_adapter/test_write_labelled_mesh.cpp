// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of mrf/mesh/write_labelled_mesh.hpp and palette.hpp.

#include <mrf/mesh/write_labelled_mesh.hpp>

#include <gtest/gtest.h>

#include <mrf/mesh/palette.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/vertex_attribute.hpp>

#include "io_test_util.hpp"

using namespace mrf::mesh;
using namespace mrf::mesh::io_test;

namespace {

using VI = SurfaceMesh::Vertex_index;

TEST(Palette, OkabeItoOrderAndCycle) {
  using C = std::array<std::uint8_t, 3>;
  EXPECT_EQ(label_colour(0), (C{0xE6, 0x9F, 0x00}));
  EXPECT_EQ(label_colour(1), (C{0x56, 0xB4, 0xE9}));
  EXPECT_EQ(label_colour(2), (C{0x00, 0x9E, 0x73}));
  EXPECT_EQ(label_colour(3), (C{0xF0, 0xE4, 0x42}));
  EXPECT_EQ(label_colour(4), (C{0x00, 0x72, 0xB2}));
  EXPECT_EQ(label_colour(5), (C{0xD5, 0x5E, 0x00}));
  EXPECT_EQ(label_colour(6), (C{0xCC, 0x79, 0xA7}));
  EXPECT_EQ(label_colour(7), (C{0x99, 0x99, 0x99}));
  EXPECT_EQ(label_colour(24), label_colour(0));
  EXPECT_EQ(label_colour(255), label_colour(15));
}

void expect_round_trip(bool binary) {
  TempDir dir;
  const SurfaceMesh mesh = sample_mesh();
  const std::vector<std::uint8_t> labels{0, 1, 2, 9, 255, 3};
  const std::string path = dir.file("out.ply");
  write_labelled_ply(path, mesh, labels, binary);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.ply"});

  const std::string bytes = slurp(path);
  EXPECT_EQ(bytes.rfind(std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") + " 1.0\n", 0), 0u);
  for (const char* line : {"element vertex 6\n", "property double x\n", "property uchar red\n",
                           "property int label\n", "element face 2\n",
                           "property list uchar int vertex_indices\n"})
    EXPECT_CONTAINS(bytes, line);

  const MeshInput back = read_mesh(path);
  EXPECT_TRUE(back.warnings.empty());
  ASSERT_EQ(back.mesh.number_of_vertices(), 6u);
  ASSERT_EQ(back.mesh.number_of_faces(), 2u);
  for (const auto v : mesh.vertices()) EXPECT_EQ(back.mesh.point(v), mesh.point(v)) << v;
  for (const auto f : mesh.faces()) {
    std::vector<std::uint32_t> a, b;
    for (const auto v : mesh.vertices_around_face(mesh.halfedge(f))) a.push_back(v.idx());
    for (const auto v : back.mesh.vertices_around_face(back.mesh.halfedge(f))) b.push_back(v.idx());
    EXPECT_EQ(a, b) << f;
  }
  EXPECT_TRUE(back.mesh.is_isolated(VI(5)));
  const Eigen::MatrixXd label = vertex_attribute(back, "ply:label");
  const Eigen::MatrixXd red = vertex_attribute(back, "ply:red");
  const Eigen::MatrixXd blue = vertex_attribute(back, "ply:blue");
  for (int v = 0; v < 6; ++v) {
    EXPECT_EQ(label(v, 0), labels[v]);
    EXPECT_EQ(red(v, 0), label_colour(labels[v])[0]);
    EXPECT_EQ(blue(v, 0), label_colour(labels[v])[2]);
  }
}

TEST(WriteLabelledPly, BinaryRoundTrip) { expect_round_trip(true); }
TEST(WriteLabelledPly, AsciiRoundTrip) { expect_round_trip(false); }

TEST(WriteLabelledPly, BinaryLayoutIsLittleEndianDoubles) {
  TempDir dir;
  SurfaceMesh m;
  m.add_vertex(Point(1.5, -2, 0.25));
  const std::string path = dir.file("one.ply");
  write_labelled_ply(path, m, std::vector<std::uint8_t>{4});
  const std::string bytes = slurp(path);
  const std::string body = bytes.substr(bytes.find("end_header\n") + 11);
  ASSERT_EQ(body.size(), 3 * 8 + 3 + 4u);
  Bytes expected;
  expected.put(1.5).put(-2.0).put(0.25).put<std::uint8_t>(0x00).put<std::uint8_t>(0x72).put<std::uint8_t>(0xB2).put<std::int32_t>(4);
  EXPECT_EQ(body, expected.str());
}

TEST(WriteLabelledPly, SampleDinoRoundTrip) {
  TempDir dir;
  const MeshInput dino = read_mesh(data_file("dino.off"));
  std::vector<std::uint8_t> labels(dino.mesh.number_of_vertices());
  for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = static_cast<std::uint8_t>(i % 5);
  const std::string path = dir.file("dino.ply");
  write_labelled_ply(path, dino.mesh, labels);
  const MeshInput back = read_mesh(path);
  ASSERT_EQ(back.mesh.number_of_vertices(), 3916u);
  EXPECT_EQ(back.mesh.number_of_faces(), 7828u);
  EXPECT_EQ(back.mesh.point(VI(3915)), dino.mesh.point(VI(3915)));
  EXPECT_EQ(vertex_attribute(back, "ply:label")(3914, 0), 3914 % 5);
}

TEST(WriteLabelledPly, ErrorsLeaveNoFile) {
  TempDir dir;
  const SurfaceMesh mesh = sample_mesh();
  const std::string path = dir.file("out.ply");
  EXPECT_EQ(error_of([&] { write_labelled_ply(path, mesh, std::vector<std::uint8_t>{1, 2}); }),
            path + ": 2 labels for 6 vertices");
  const std::string missing = dir.file("no/such/folder.ply");
  const std::vector<std::uint8_t> labels(6, 0);
  EXPECT_CONTAINS(error_of([&] { write_labelled_ply(missing, mesh, labels); }), missing + ": cannot create");
  EXPECT_TRUE(dir.entries().empty());
}

}  // namespace
