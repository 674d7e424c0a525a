// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of mrf/mesh/write_labelled_elements.hpp: face and edge labels written
// as PLY and read back through read_mesh.

#include <mrf/mesh/write_labelled_elements.hpp>

#include <tuple>

#include <gtest/gtest.h>

#include <mrf/mesh/element_attribute.hpp>
#include <mrf/mesh/generate.hpp>
#include <mrf/mesh/palette.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/vertex_attribute.hpp>
#include <mrf/mesh/write_labelled_mesh.hpp>

#include "io_test_util.hpp"

using namespace mrf::mesh;
using namespace mrf::mesh::io_test;

namespace {

using VI = SurfaceMesh::Vertex_index;

void expect_same_mesh(const SurfaceMesh& a, const SurfaceMesh& b) {
  ASSERT_EQ(a.number_of_vertices(), b.number_of_vertices());
  ASSERT_EQ(a.number_of_faces(), b.number_of_faces());
  for (const auto v : a.vertices()) EXPECT_EQ(a.point(v), b.point(v)) << v;
  for (const auto f : a.faces()) {
    std::vector<std::uint32_t> x, y;
    for (const auto v : a.vertices_around_face(a.halfedge(f))) x.push_back(v.idx());
    for (const auto v : b.vertices_around_face(b.halfedge(f))) y.push_back(v.idx());
    EXPECT_EQ(x, y) << f;
  }
}

TEST(WriteLabelledElements, FaceLabelsRoundTrip) {
  for (const bool binary : {true, false}) {
    TempDir dir;
    const SurfaceMesh mesh = sample_mesh();
    const std::vector<std::uint8_t> labels{3, 254};
    const std::string path = dir.file("faces.ply");
    write_labelled_mesh(path, mesh, SiteKind::face, labels, binary);
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"faces.ply"});
    const std::string bytes = slurp(path);
    EXPECT_CONTAINS(bytes, "element face 2\nproperty list uchar int vertex_indices\nproperty uchar red\n"
                           "property uchar green\nproperty uchar blue\nproperty int label\nend_header\n");

    const MeshInput back = read_mesh(path);
    EXPECT_TRUE(back.warnings.empty());
    expect_same_mesh(mesh, back.mesh);
    EXPECT_TRUE(ply_vertex_property_names(back.mesh).empty()) << "vertices carry no colour";
    const Eigen::MatrixXd label = element_attribute(back, SiteKind::face, "ply:label");
    const Eigen::MatrixXd green = element_attribute(back, SiteKind::face, "ply:green");
    for (int f = 0; f < 2; ++f) {
      EXPECT_EQ(label(f, 0), labels[f]) << binary;
      EXPECT_EQ(green(f, 0), label_colour(labels[f])[1]);
    }
  }
}

TEST(WriteLabelledElements, MajorityOfIncidentEdges) {
  const SurfaceMesh mesh = sample_mesh();
  // Edges 01 03 12 14 23 24 (edge_vertex_pairs order).
  const std::vector<std::uint8_t> labels{2, 1, 2, 5, 1, 5};
  // Vertex 0: 01=2, 03=1 -> tie, smallest = 1. Vertex 1: 01=2, 12=2, 14=5 -> 2.
  // Vertex 2: 12=2, 23=1, 24=5 -> tie of three, 1. Vertex 3: 03=1, 23=1 -> 1.
  // Vertex 4: 14=5, 24=5 -> 5. Vertex 5 is isolated -> 0.
  EXPECT_EQ(vertex_labels_from_edges(mesh, labels), (std::vector<std::uint8_t>{1, 2, 1, 1, 5, 0}));
  EXPECT_THROW(vertex_labels_from_edges(mesh, std::vector<std::uint8_t>(5, 0)), mrf::Error);
}

TEST(WriteLabelledElements, EdgeLabelsRoundTrip) {
  for (const bool binary : {true, false}) {
    TempDir dir;
    const SurfaceMesh mesh = sample_mesh();
    const std::vector<std::uint8_t> labels{2, 1, 2, 5, 1, 5};
    const std::string path = dir.file("edges.ply");
    write_labelled_mesh(path, mesh, SiteKind::edge, labels, binary);
    const std::string bytes = slurp(path);
    EXPECT_CONTAINS(bytes, "element edge 6\nproperty int vertex1\nproperty int vertex2\n");
    if (!binary) {
      // Edge records in edge-site order, after the faces.
      EXPECT_CONTAINS(bytes, "\n0 1 0 158 115 2\n0 3 86 180 233 1\n1 2 0 158 115 2\n");
      EXPECT_CONTAINS(bytes, "\n2 4 213 94 0 5\n");
    }
    const MeshInput back = read_mesh(path);
    EXPECT_TRUE(back.warnings.empty());
    expect_same_mesh(mesh, back.mesh);
    EXPECT_EQ(back.mesh.number_of_edges(), labels.size());
    const Eigen::MatrixXd label = element_attribute(back, SiteKind::vertex, "ply:label");
    const Eigen::MatrixXd red = vertex_attribute(back, "ply:red");
    const std::vector<std::uint8_t> expected = vertex_labels_from_edges(mesh, labels);
    for (int v = 0; v < 6; ++v) {
      EXPECT_EQ(label(v, 0), expected[v]);
      EXPECT_EQ(red(v, 0), label_colour(expected[v])[0]);
    }
  }
}

TEST(WriteLabelledElements, VertexKindIsWriteLabelledPly) {
  TempDir dir;
  const SurfaceMesh mesh = sample_mesh();
  const std::vector<std::uint8_t> labels{0, 1, 2, 3, 4, 5};
  write_labelled_mesh(dir.file("a.ply"), mesh, SiteKind::vertex, labels);
  write_labelled_ply(dir.file("b.ply"), mesh, labels);
  EXPECT_EQ(slurp(dir.file("a.ply")), slurp(dir.file("b.ply")));
}

TEST(WriteLabelledElements, WrongCountsLeaveNoFile) {
  TempDir dir;
  const SurfaceMesh mesh = sample_mesh();
  const std::string path = dir.file("x.ply");
  const std::string faces = error_of([&] {
    write_labelled_mesh(path, mesh, SiteKind::face, std::vector<std::uint8_t>(3, 0));
  });
  EXPECT_CONTAINS(faces, "3 labels for 2 faces");
  const std::string edges = error_of([&] {
    write_labelled_mesh(path, mesh, SiteKind::edge, std::vector<std::uint8_t>(2, 0));
  });
  EXPECT_CONTAINS(edges, "2 labels for 6 edges");
  EXPECT_THROW(write_labelled_mesh(dir.file("missing/x.ply"), mesh, SiteKind::face, std::vector<std::uint8_t>(2, 0)),
               mrf::Error);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(WriteLabelledElements, SampleMeshFaceLabels) {
  TempDir dir;
  const MeshInput in = read_mesh(data_file("elephant.off"));
  std::vector<std::uint8_t> labels(in.mesh.number_of_faces());
  for (std::size_t f = 0; f < labels.size(); ++f) labels[f] = static_cast<std::uint8_t>(f % 3);
  const std::string path = dir.file("elephant.ply");
  write_labelled_mesh(path, in.mesh, SiteKind::face, labels);
  const MeshInput back = read_mesh(path);
  ASSERT_EQ(back.mesh.number_of_faces(), in.mesh.number_of_faces());
  ASSERT_EQ(back.mesh.number_of_vertices(), in.mesh.number_of_vertices());
  const Eigen::MatrixXd label = element_attribute(back, SiteKind::face, "ply:label");
  for (std::size_t f = 0; f < labels.size(); ++f) ASSERT_EQ(label(f, 0), labels[f]) << f;
}

// A torus of 120,000 vertices and 240,000 faces (several chunks of every
// section) as OFF text, with a face of a repeated vertex after every 50,000th
// face, which reading skips: the writers' chunks of mesh faces then hold
// skipped faces too.
MeshInput big_mesh_with_skipped_faces() {
  const SurfaceMesh torus_mesh = torus(3.0, 1.0, 400, 300);
  std::string off = "OFF\n" + std::to_string(torus_mesh.number_of_vertices()) + " " +
                    std::to_string(torus_mesh.number_of_faces() + torus_mesh.number_of_faces() / 50000) + " 0\n";
  for (const auto v : torus_mesh.vertices()) {
    const auto& p = torus_mesh.point(v);
    off += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  }
  std::size_t written = 0;
  for (const auto f : torus_mesh.faces()) {
    off += "3";
    for (const auto v : torus_mesh.vertices_around_face(torus_mesh.halfedge(f))) off += " " + std::to_string(v.idx());
    off += "\n";
    if (++written % 50000 == 0) off += "3 7 7 8\n";
  }
  return read_mesh_data(off, "off", "torus.off");
}

// The file of any thread count is the file of one thread, and reads back as
// the mesh, its skipped faces and the labels.
TEST(WriteLabelledElements, ThreadsWriteTheFileOfOneThread) {
  const MeshInput in = big_mesh_with_skipped_faces();
  ASSERT_EQ(in.skipped_faces.size(), 4u);
  ASSERT_GT(in.mesh.number_of_faces(), 3u << 16);
  TempDir dir;
  for (const SiteKind kind : {SiteKind::vertex, SiteKind::face, SiteKind::edge}) {
    const std::size_t n = site_count(in.mesh, kind);
    std::vector<std::uint8_t> labels(n);
    std::vector<double> quality(n);
    for (std::size_t s = 0; s < n; ++s) labels[s] = static_cast<std::uint8_t>(s * 7 % 5), quality[s] = 0.25 * (s % 4);
    for (const auto& [format, binary, ext] : {std::tuple{MeshFormat::ply, true, ".ply"},
                                              std::tuple{MeshFormat::ply, false, ".ply"},
                                              std::tuple{MeshFormat::off, false, ".off"},
                                              std::tuple{MeshFormat::obj, false, ".obj"}}) {
      const std::string one = dir.file(std::string("one") + ext), many = dir.file(std::string("many") + ext);
      write_labelled_mesh(one, in, kind, labels, format, binary, quality, 1);
      const std::string expected = slurp(one);
      for (const int threads : {2, 3, 0}) {
        write_labelled_mesh(many, in, kind, labels, format, binary, quality, threads);
        ASSERT_EQ(slurp(many), expected) << to_string(kind) << ext << " binary " << binary << " threads " << threads;
      }
      if (format != MeshFormat::ply) continue;
      const MeshInput back = read_mesh(one);
      ASSERT_EQ(back.mesh.number_of_vertices(), in.mesh.number_of_vertices());
      ASSERT_EQ(back.mesh.number_of_faces() + back.skipped_faces.size(),
                in.mesh.number_of_faces() + in.skipped_faces.size());
      if (kind != SiteKind::face) continue;
      // Face j of the file: the skipped ones are labelled -1, the others in order.
      const Eigen::MatrixXd label = element_attribute(back, SiteKind::face, "ply:label");
      for (std::size_t f = 0; f < in.mesh.number_of_faces(); ++f) ASSERT_EQ(label(f, 0), labels[f]) << f;
    }
  }
}

}  // namespace
