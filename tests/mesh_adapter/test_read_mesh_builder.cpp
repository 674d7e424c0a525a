// SPDX-License-Identifier: GPL-3.0-or-later
// read_mesh builds its halfedge mesh without Surface_mesh::add_face; these
// tests hold it to the plain construction (add_vertex, then add_face per face,
// skipping faces with a repeated vertex or refused by add_face) on inputs that
// reach every branch of the face insertion: faces refused at non-manifold
// vertices and edges, holes closed in any order, patches relinked around a
// vertex with several fans, polygons, duplicates and flipped faces. Then the
// number forms the text readers take.

#include <mrf/mesh/read_mesh.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "temp_dir.hpp"

using namespace mrf::mesh;

namespace {

using Faces = std::vector<std::vector<std::uint32_t>>;

// The mesh the plain CGAL construction makes of n vertices and faces, with the
// indices of the faces it leaves out.
SurfaceMesh plain_mesh(std::size_t n, const Faces& faces, std::vector<std::size_t>& skipped) {
  SurfaceMesh mesh;
  for (std::size_t i = 0; i < n; ++i) mesh.add_vertex(Point(double(i), double(i % 7), double(i % 3)));
  for (std::size_t f = 0; f < faces.size(); ++f) {
    std::vector<SurfaceMesh::Vertex_index> corners;
    for (const std::uint32_t v : faces[f]) corners.emplace_back(v);
    std::vector<SurfaceMesh::Vertex_index> sorted = corners;
    std::sort(sorted.begin(), sorted.end());
    if (sorted.size() < 3 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end() ||
        mesh.add_face(corners) == SurfaceMesh::null_face())
      skipped.push_back(f);
  }
  return mesh;
}

std::string off_text(std::size_t n, const Faces& faces) {
  std::string text = "OFF\n" + std::to_string(n) + " " + std::to_string(faces.size()) + " 0\n";
  for (std::size_t i = 0; i < n; ++i)
    text += std::to_string(i) + " " + std::to_string(i % 7) + " " + std::to_string(i % 3) + "\n";
  for (const auto& face : faces) {
    text += std::to_string(face.size());
    for (const std::uint32_t v : face) text += " " + std::to_string(v);
    text += "\n";
  }
  return text;
}

// Every link of the two meshes is the same: halfedge targets, next, prev and
// faces, the halfedge of each vertex and face; and the same faces are skipped.
void expect_same_build(std::size_t n, const Faces& faces, const std::string& what) {
  std::vector<std::size_t> expected_skips;
  const SurfaceMesh expected = plain_mesh(n, faces, expected_skips);
  const MeshInput input = read_mesh_data(off_text(n, faces), "off", what);
  const SurfaceMesh& got = input.mesh;
  ASSERT_EQ(got.number_of_vertices(), expected.number_of_vertices()) << what;
  ASSERT_EQ(got.number_of_halfedges(), expected.number_of_halfedges()) << what;
  ASSERT_EQ(got.number_of_edges(), expected.number_of_edges()) << what;
  ASSERT_EQ(got.number_of_faces(), expected.number_of_faces()) << what;
  std::vector<std::size_t> skips;
  for (const SkippedFace& s : input.skipped_faces) skips.push_back(s.index);
  EXPECT_EQ(skips, expected_skips) << what;
  for (const auto h : expected.halfedges()) {
    ASSERT_EQ(got.target(h), expected.target(h)) << what << ", halfedge " << h.idx();
    ASSERT_EQ(got.next(h), expected.next(h)) << what << ", halfedge " << h.idx();
    ASSERT_EQ(got.prev(h), expected.prev(h)) << what << ", halfedge " << h.idx();
    ASSERT_EQ(got.face(h), expected.face(h)) << what << ", halfedge " << h.idx();
  }
  for (const auto v : expected.vertices()) ASSERT_EQ(got.halfedge(v), expected.halfedge(v)) << what << ", " << v;
  for (const auto f : expected.faces()) ASSERT_EQ(got.halfedge(f), expected.halfedge(f)) << what << ", " << f;
  EXPECT_TRUE(got.is_valid(false)) << what;
}

// The triangles of a w × h grid of squares, closed into a torus when `closed`.
Faces grid(std::uint32_t w, std::uint32_t h, bool closed, std::size_t& n) {
  const std::uint32_t cols = closed ? w : w + 1, rows = closed ? h : h + 1;
  n = std::size_t(cols) * rows;
  const auto at = [&](std::uint32_t x, std::uint32_t y) { return (y % rows) * cols + x % cols; };
  Faces faces;
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x) {
      faces.push_back({at(x, y), at(x + 1, y), at(x + 1, y + 1)});
      faces.push_back({at(x, y), at(x + 1, y + 1), at(x, y + 1)});
    }
  return faces;
}

}  // namespace

TEST(ReadMeshBuilder, RandomSoupsOverFewVertices) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = 3 + rng() % 30;
    Faces faces(1 + rng() % 80);
    for (auto& face : faces) {
      const std::size_t size = 3 + (rng() % 4 == 0 ? rng() % 4 : 0);
      for (std::size_t k = 0; k < size; ++k) face.push_back(static_cast<std::uint32_t>(rng() % n));
    }
    expect_same_build(n, faces, "soup " + std::to_string(trial));
  }
}

TEST(ReadMeshBuilder, GridsInAnyFaceOrder) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    std::size_t n = 0;
    Faces faces = grid(2 + rng() % 9, 2 + rng() % 9, trial % 2 == 0, n);
    std::shuffle(faces.begin(), faces.end(), rng);
    if (trial % 3 == 1) faces.resize(faces.size() * 3 / 4);  // holes
    if (trial % 3 == 2) {
      for (auto& face : faces)
        if (rng() % 20 == 0) std::reverse(face.begin(), face.end());  // inconsistent orientation
      for (int k = 0; k < 3; ++k) faces.push_back(faces[rng() % faces.size()]);  // duplicates
      // Triangles across the grid: non-manifold edges and vertices.
      for (int k = 0; k < 3; ++k)
        faces.push_back({static_cast<std::uint32_t>(rng() % n), static_cast<std::uint32_t>(rng() % n),
                         static_cast<std::uint32_t>(rng() % n)});
    }
    expect_same_build(n, faces, "grid " + std::to_string(trial));
  }
}

TEST(ReadMeshBuilder, PolygonsAndFansAtOneVertex) {
  // Quads and a pentagon, then triangle fans around vertex 0 added out of
  // order: separate fans that later join, and a fan that cannot.
  std::size_t n = 0;
  Faces faces = grid(4, 3, false, n);
  Faces quads;
  for (std::size_t f = 0; f + 1 < faces.size(); f += 2)
    quads.push_back({faces[f][0], faces[f][1], faces[f][2], faces[f + 1][2]});
  quads.push_back({0, 1, 2, 3, 4});
  expect_same_build(n, quads, "quads");
  const std::uint32_t ring = 8;
  Faces fan;
  for (std::uint32_t k : {0u, 4u, 2u, 6u, 1u, 5u, 3u, 7u}) fan.push_back({0, 1 + k, 1 + (k + 1) % ring});
  fan.push_back({0, 2, 1});  // reversed copy of a face
  expect_same_build(1 + ring, fan, "fan");
}

// The text readers take plain numbers in place and hand anything else to the
// token reader: both give the same points and faces, and the token reader the
// messages.
TEST(ReadMeshText, NumbersInEveryFormReadAlike) {
  const auto expect_tetra_faces = [](const MeshInput& in, const std::string& what) {
    ASSERT_EQ(in.mesh.number_of_vertices(), 4u) << what;
    const double expected[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (std::uint32_t i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(in.mesh.point(SurfaceMesh::Vertex_index(i))[c], expected[i][c]) << what << ", vertex " << i;
    ASSERT_EQ(in.mesh.number_of_faces(), 2u) << what;
    std::vector<std::uint32_t> corners;
    for (const auto f : in.mesh.faces())
      for (const auto v : in.mesh.vertices_around_face(in.mesh.halfedge(f))) corners.push_back(v.idx());
    // Each face from its first corner: its halfedge runs from the last corner to the first.
    EXPECT_EQ(corners, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3})) << what;
  };
  // Signs, exponents, tabs, CR LF, comments right after a number, extra numbers.
  expect_tetra_faces(read_mesh_data("OFF\n4 2 0\n0 0 0\n+1 -0e5 0.0e0\n0 1.0e0 0#c\n0\t0\t1 9 9\r\n"
                                    "3 0 1 2\n3\t0 2 3 # c\r\n",
                                    "off", "a.off"),
                     "OFF");
  expect_tetra_faces(read_mesh_data("v 0 0 0\nv +1 0 0\nv 0 1e0 0 1\r\nv\t0 0 1\nf 1/1/1 2//2 3\nf -4 3/3 4\r\n",
                                    "obj", "a.obj"),
                     "OBJ");
  expect_tetra_faces(read_mesh_data("ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
                                    "property double z\nelement face 2\nproperty list uchar int vertex_indices\n"
                                    "end_header\n0 0 0\n+1 0 0\n0 1e0 0\r\n0\t0 1\n3 0 1 +2\n3 0 2 3",
                                    "ply", "a.ply"),
                     "PLY");
  // Tokens that are not plain numbers.
  EXPECT_EQ(mrf::test::error_of([] { read_mesh_data("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1.5.3 0\n3 0 1 2\n", "off", "b.off"); }),
            "b.off: not a valid OFF file (vertex 2 of 3: not a number: '1.5.3')");
  EXPECT_EQ(mrf::test::error_of([] { read_mesh_data("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 # 0\n3 0 1 2\n", "off", "c.off"); }),
            "c.off: not a valid OFF file (cannot read vertex 2 of 3: 2 numbers, expected 3)");
  EXPECT_EQ(mrf::test::error_of([] { read_mesh_data("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "off", "d.off"); }),
            "d.off: not a valid OFF file (cannot read face 0 of 1: 3 vertices, 2 numbers on its line)");
  EXPECT_EQ(mrf::test::error_of([] { read_mesh_data("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1x 2\n", "off", "e.off"); }),
            "e.off: not a valid OFF file (face 0 of 1: '1x' is not a vertex index)");
  EXPECT_EQ(mrf::test::error_of([] { read_mesh_data("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2x/1 3\n", "obj", "f.obj"); }),
            "f.obj:4: bad face vertex '2x/1'");
  EXPECT_EQ(mrf::test::error_of([] {
              read_mesh_data("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n",
                             "ply", "g.ply");
            }),
            "g.ply: not a valid PLY file (face 0: not an integer: '1.5')");
  // Out of range: infinite coordinates (refused as such), indices out of range.
  EXPECT_EQ(mrf::test::error_of([] { read_mesh_data("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1e999 0\n3 0 1 2\n", "off", "h.off"); }),
            "h.off: vertex 2 has a non-finite coordinate");
  EXPECT_EQ(mrf::test::error_of([] {
              read_mesh_data("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99999999999999999999\n", "off", "i.off");
            }),
            "i.off: face 0 has vertex index 9223372036854775807, out of range [0, 3)");
}
