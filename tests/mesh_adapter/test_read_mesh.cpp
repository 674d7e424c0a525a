// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of mrf/mesh/read_mesh.hpp: every format, vertex order, skipped faces, errors.

#include <mrf/mesh/read_mesh.hpp>
#include <mrf/memory_limit.hpp>

#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "io_test_util.hpp"

using namespace mrf::mesh;
using namespace mrf::mesh::io_test;

namespace {

using VI = SurfaceMesh::Vertex_index;

void expect_point(const SurfaceMesh& mesh, std::size_t i, double x, double y, double z) {
  const Point& p = mesh.point(VI(static_cast<std::uint32_t>(i)));
  EXPECT_EQ(p.x(), x) << "vertex " << i;
  EXPECT_EQ(p.y(), y) << "vertex " << i;
  EXPECT_EQ(p.z(), z) << "vertex " << i;
}

// Vertex indices of face f, in order.
std::vector<std::uint32_t> face_vertices(const SurfaceMesh& mesh, std::size_t f) {
  std::vector<std::uint32_t> ids;
  const SurfaceMesh::Face_index face(static_cast<std::uint32_t>(f));
  for (const auto v : mesh.vertices_around_face(mesh.halfedge(face))) ids.push_back(v.idx());
  return ids;
}

// The same cyclic sequence, whatever vertex the halfedge cycle starts at.
bool same_cycle(std::vector<std::uint32_t> a, const std::vector<std::uint32_t>& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a == b) return true;
    std::rotate(a.begin(), a.begin() + 1, a.end());
  }
  return false;
}

// A unit square (quad 0 1 2 3), a triangle on its edge 1-2, and isolated vertex 5.
const char* const square_off =
    "OFF\n"
    "# a comment\n"
    "6 2 0\n"
    "0 0 0\n"
    "1 0 0\n"
    "1 1 0\n"
    "0 1 0\n"
    "2 0.5 0.25\n"
    "7 8 9\n"
    "4 0 1 2 3\n"
    "3 1 4 2\n";

void expect_square(const MeshInput& in) {
  const SurfaceMesh& m = in.mesh;
  ASSERT_EQ(m.number_of_vertices(), 6u);
  ASSERT_EQ(m.number_of_faces(), 2u);
  expect_point(m, 0, 0, 0, 0);
  expect_point(m, 2, 1, 1, 0);
  expect_point(m, 4, 2, 0.5, 0.25);
  expect_point(m, 5, 7, 8, 9);
  EXPECT_TRUE(m.is_isolated(VI(5)));
  EXPECT_TRUE(same_cycle(face_vertices(m, 0), {0, 1, 2, 3}));
  EXPECT_TRUE(same_cycle(face_vertices(m, 1), {1, 4, 2}));
  EXPECT_TRUE(in.warnings.empty());
}

TEST(ReadMesh, Off) {
  TempDir dir;
  const std::string path = dir.write("square.off", square_off);
  const MeshInput in = read_mesh(path);
  EXPECT_EQ(in.path, path);
  expect_square(in);
  EXPECT_TRUE(ply_vertex_property_names(in.mesh).empty());
}

TEST(ReadMesh, ExtensionIsCaseInsensitive) {
  TempDir dir;
  expect_square(read_mesh(dir.write("SQUARE.OFF", square_off)));
}

TEST(ReadMesh, CoffWithColoursAndNoff) {
  TempDir dir;
  const MeshInput coff = read_mesh(dir.write("c.off",
                                             "COFF\n3 1 0\n"
                                             "0 0 0 255 0 0 255\n"
                                             "1 0 0 0 255 0 255\n"
                                             "0 1 0 0 0 255 255\n"
                                             "3 0 1 2 10 20 30\n"));
  ASSERT_EQ(coff.mesh.number_of_vertices(), 3u);
  expect_point(coff.mesh, 1, 1, 0, 0);
  EXPECT_EQ(coff.mesh.number_of_faces(), 1u);
  const MeshInput noff = read_mesh(dir.write("n.off",
                                             "NOFF\n3 1 0\n"
                                             "0 0 0 0 0 1\n"
                                             "1 0 0 0 0 1\n"
                                             "0 1.5 0 0 0 1\n"
                                             "3 0 1 2\n"));
  expect_point(noff.mesh, 2, 0, 1.5, 0);
  EXPECT_EQ(noff.mesh.number_of_faces(), 1u);
}

TEST(ReadMesh, BinaryOff) {
  TempDir dir;
  Bytes b(/*big_endian=*/true);
  b.text("OFF BINARY\n").put<std::int32_t>(4).put<std::int32_t>(1).put<std::int32_t>(0);
  for (float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 1.f, 1.f, 0.f, 0.f, 1.f, 0.5f}) b.put(c);
  b.put<std::int32_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2).put<std::int32_t>(0);
  const MeshInput in = read_mesh(dir.write("b.off", b.str()));
  ASSERT_EQ(in.mesh.number_of_vertices(), 4u);
  expect_point(in.mesh, 3, 0, 1, 0.5);
  EXPECT_EQ(in.mesh.number_of_faces(), 1u);
  EXPECT_TRUE(in.mesh.is_isolated(VI(3)));
}

TEST(ReadMesh, Obj) {
  TempDir dir;
  const MeshInput in = read_mesh(dir.write("square.obj",
                                           "# comment\n"
                                           "mtllib x.mtl\n"
                                           "o thing\n"
                                           "v 0 0 0\n"
                                           "v 1 0 0\n"
                                           "v\t1 1 0\n"
                                           "v 0 1 0\r\n"
                                           "vt 0 0\n"
                                           "vn 0 0 1\n"
                                           "v 2 0.5 0.25\n"
                                           "v 7 8 9 1.0\n"
                                           "usemtl m\n"
                                           "s off\n"
                                           "f 1/1/1 2/1/1 3//1 4\n"
                                           "f\t-5\t-2\t3/1\r\n"));  // 6 vertices so far: 1, 4, 2
  ASSERT_EQ(in.mesh.number_of_vertices(), 6u);
  expect_point(in.mesh, 2, 1, 1, 0);
  expect_point(in.mesh, 5, 7, 8, 9);
  ASSERT_EQ(in.mesh.number_of_faces(), 2u);
  EXPECT_TRUE(same_cycle(face_vertices(in.mesh, 0), {0, 1, 2, 3}));
  EXPECT_TRUE(same_cycle(face_vertices(in.mesh, 1), {1, 4, 2}));
  EXPECT_TRUE(in.mesh.is_isolated(VI(5)));
  EXPECT_TRUE(in.warnings.empty());
}

TEST(ReadMesh, ObjRelativeIndices) {
  TempDir dir;
  const MeshInput in = read_mesh(dir.write("r.obj",
                                           "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                           "f -3 -2 -1\n"
                                           "v 1 1 0\n"
                                           "f -3 -1 -2\n"));
  ASSERT_EQ(in.mesh.number_of_faces(), 2u);
  EXPECT_TRUE(same_cycle(face_vertices(in.mesh, 0), {0, 1, 2}));
  EXPECT_TRUE(same_cycle(face_vertices(in.mesh, 1), {1, 3, 2}));
}

TEST(ReadMesh, ObjWithoutFacesKeepsVertices) {
  TempDir dir;
  const MeshInput in = read_mesh(dir.write("p.obj", "v 0 0 0\nv 1 2 3\n"));
  EXPECT_EQ(in.mesh.number_of_vertices(), 2u);
  EXPECT_EQ(in.mesh.number_of_faces(), 0u);
}

std::string ascii_stl() {
  return "solid two\n"
         " facet normal 0 0 1\n  outer loop\n"
         "   vertex 0 0 0\n   vertex 1 0 0\n   vertex 1 1 0\n"
         "  endloop\n endfacet\n"
         " facet normal 0 0 1\n  outer loop\n"
         "   vertex 0 0 0\n   vertex 1 1 0\n   vertex 0 1 -0\n"
         "  endloop\n endfacet\n"
         "endsolid two\n";
}

TEST(ReadMesh, AsciiStlMergesEqualPoints) {
  TempDir dir;
  const MeshInput in = read_mesh(dir.write("two.stl", ascii_stl()));
  ASSERT_EQ(in.mesh.number_of_vertices(), 4u);  // numbered by first appearance
  expect_point(in.mesh, 0, 0, 0, 0);
  expect_point(in.mesh, 1, 1, 0, 0);
  expect_point(in.mesh, 2, 1, 1, 0);
  expect_point(in.mesh, 3, 0, 1, 0);
  ASSERT_EQ(in.mesh.number_of_faces(), 2u);
  EXPECT_TRUE(same_cycle(face_vertices(in.mesh, 1), {0, 2, 3}));
}

std::string binary_stl(const std::vector<std::array<float, 9>>& triangles, const std::string& header) {
  Bytes b;
  std::string h = header;
  h.resize(80, ' ');
  b.text(h).put<std::uint32_t>(static_cast<std::uint32_t>(triangles.size()));
  for (const auto& t : triangles) {
    b.put(0.f).put(0.f).put(1.f);
    for (float c : t) b.put(c);
    b.put<std::uint16_t>(0);
  }
  return b.str();
}

TEST(ReadMesh, BinaryStlEvenWithSolidHeader) {
  TempDir dir;
  const std::vector<std::array<float, 9>> tris{{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 0, 0, 1, 0}};
  for (const char* header : {"binary", "solid but binary"}) {
    const MeshInput in = read_mesh(dir.write("b.stl", binary_stl(tris, header)));
    ASSERT_EQ(in.mesh.number_of_vertices(), 4u) << header;
    expect_point(in.mesh, 3, 0, 1, 0);
    EXPECT_EQ(in.mesh.number_of_faces(), 2u);
  }
}

TEST(ReadMesh, BinaryStlNanIsAnError) {
  TempDir dir;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::string path =
      dir.write("n.stl", binary_stl({{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, nan, 0, 0, 1, 0}}, "x"));
  EXPECT_EQ(error_of([&] { read_mesh(path); }), path + ": triangle 1 has a non-finite coordinate");
}

const char* const ply_header_tail =
    "element face 2\n"
    "property list uchar int vertex_indices\n"
    "end_header\n";

TEST(ReadMesh, AsciiPlyWithProperties) {
  TempDir dir;
  const MeshInput in = read_mesh(dir.write("q.ply", std::string("ply\r\nformat ascii 1.0\n"
                                                                "comment made by hand\n"
                                                                "element vertex 5\n"
                                                                "property float x\n"
                                                                "property float y\n"
                                                                "property float z\n"
                                                                "property float quality\n"
                                                                "property uchar flags\n") +
                                                        ply_header_tail +
                                                        "0 0 0 0.5 1\n1 0 0 1.5 2\n1 1 0 2.5 3\n"
                                                        "0 1 0 -1 4\n5 5 5 0 255\n"
                                                        "4 0 1 2 3\n3 1 0 4\n"));
  ASSERT_EQ(in.mesh.number_of_vertices(), 5u);
  expect_point(in.mesh, 4, 5, 5, 5);
  EXPECT_EQ(in.mesh.number_of_faces(), 2u);
  EXPECT_EQ(ply_vertex_property_names(in.mesh), (std::vector<std::string>{"flags", "quality"}));
  const auto [quality, found] =
      in.mesh.property_map<VI, double>(std::string(ply_property_prefix) + "quality");
  ASSERT_TRUE(found);
  EXPECT_EQ(quality[VI(3)], -1);
  EXPECT_EQ(quality[VI(1)], 1.5);
}

std::string binary_ply(bool big) {
  Bytes b(big);
  b.text(std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
         " 1.0\n"
         "element vertex 4\n"
         "property double x\nproperty double y\nproperty double z\n"
         "property float quality\nproperty int id\nproperty uchar red\nproperty short s\n"
         "property list uchar int ignored_list\n"
         "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
         "element face 1\n"
         "property uchar face_flag\nproperty list uint uint vertex_indices\nproperty double area\n"
         "end_header\n");
  const double xyz[4][3] = {{0.1, 0.2, 0.3}, {1, 0, 0}, {0, 1, 0}, {1e-300, -2, 1e300}};
  for (int v = 0; v < 4; ++v) {
    b.put(xyz[v][0]).put(xyz[v][1]).put(xyz[v][2]);
    b.put(float(v) + 0.25f).put<std::int32_t>(-v).put<std::uint8_t>(200 + v).put<std::int16_t>(-300);
    b.put<std::uint8_t>(2).put<std::int32_t>(7).put<std::int32_t>(8);
  }
  b.put<std::int32_t>(0).put<std::int32_t>(1);
  b.put<std::uint8_t>(9).put<std::uint32_t>(3).put<std::uint32_t>(0).put<std::uint32_t>(1).put<std::uint32_t>(2);
  b.put(0.5);
  return b.str();
}

TEST(ReadMesh, BinaryPlyBothEndiannesses) {
  TempDir dir;
  for (bool big : {false, true}) {
    const MeshInput in = read_mesh(dir.write("b.ply", binary_ply(big)));
    ASSERT_EQ(in.mesh.number_of_vertices(), 4u) << big;
    expect_point(in.mesh, 0, 0.1, 0.2, 0.3);
    expect_point(in.mesh, 3, 1e-300, -2, 1e300);
    EXPECT_EQ(in.mesh.number_of_faces(), 1u);
    EXPECT_TRUE(in.mesh.is_isolated(VI(3)));
    EXPECT_EQ(ply_vertex_property_names(in.mesh),
              (std::vector<std::string>{"id", "quality", "red", "s"}));
    const auto q = in.mesh.property_map<VI, double>("v:ply:quality").first;
    const auto id = in.mesh.property_map<VI, double>("v:ply:id").first;
    const auto red = in.mesh.property_map<VI, double>("v:ply:red").first;
    const auto s = in.mesh.property_map<VI, double>("v:ply:s").first;
    EXPECT_EQ(q[VI(2)], 2.25);
    EXPECT_EQ(id[VI(3)], -3);
    EXPECT_EQ(red[VI(1)], 201);
    EXPECT_EQ(s[VI(0)], -300);
  }
}

TEST(ReadMesh, SampleDino) {
  const std::string path = data_file("dino.off");
  const MeshInput in = read_mesh(path);
  ASSERT_EQ(in.mesh.number_of_vertices(), 3916u);
  EXPECT_EQ(in.mesh.number_of_faces(), 7828u);
  EXPECT_TRUE(in.warnings.empty());
  // Compare every vertex with the file's own text (COFF: x y z r g b a).
  std::ifstream file(path);
  std::string line;
  std::getline(file, line);  // COFF
  std::size_t nv, nf, ne;
  file >> nv >> nf >> ne;
  for (std::size_t i = 0; i < nv; ++i) {
    double x, y, z, r, g, b, a;
    file >> x >> y >> z >> r >> g >> b >> a;
    const Point& p = in.mesh.point(VI(static_cast<std::uint32_t>(i)));
    ASSERT_EQ(p.x(), x) << i;
    ASSERT_EQ(p.y(), y) << i;
    ASSERT_EQ(p.z(), z) << i;
  }
  // And the first face.
  std::size_t k, a, b, c;
  file >> k >> a >> b >> c;
  EXPECT_TRUE(same_cycle(face_vertices(in.mesh, 0), {std::uint32_t(a), std::uint32_t(b), std::uint32_t(c)}));
}

TEST(ReadMesh, SampleBunny) {
  const MeshInput in = read_mesh(data_file("bunny00.off"));
  EXPECT_EQ(in.mesh.number_of_vertices(), 37706u);
}

TEST(ReadMesh, SamplePlyFiles) {
  const MeshInput b9 = read_mesh(data_file("b9.ply"));  // a point cloud: 22300 vertices, no faces
  EXPECT_EQ(b9.mesh.number_of_vertices(), 22300u);
  EXPECT_EQ(b9.mesh.number_of_faces(), 0u);
  // ASCII values keep their decimal precision, even for properties declared float.
  expect_point(b9.mesh, 0, 45.375, 52.1094, -10.6268);
  const MeshInput tetra = read_mesh(data_file("colored_tetra.ply"));
  EXPECT_EQ(tetra.mesh.number_of_vertices(), 4u);
  EXPECT_EQ(tetra.mesh.number_of_faces(), 4u);
  const auto id = tetra.mesh.property_map<VI, double>("v:ply:id");
  ASSERT_TRUE(id.second);
  EXPECT_EQ(id.first[VI(3)], 3);
}

TEST(ReadMesh, SkippedFacesAreCountedAndNamed) {
  TempDir dir;
  // Faces 0 and 1 are fine; 2 repeats face 0's edge 0->1 in the same direction
  // (orientation conflict); 3 is a third face on edge 0-1 (non-manifold);
  // 4 repeats a vertex; 5 has two vertices.
  const MeshInput in = read_mesh(dir.write("bad.off",
                                           "OFF\n5 6 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n"
                                           "3 0 1 2\n3 1 0 3\n3 0 1 4\n3 1 0 4\n3 2 2 3\n2 0 4\n"));
  EXPECT_EQ(in.mesh.number_of_faces(), 2u);
  ASSERT_EQ(in.warnings.size(), 2u);
  EXPECT_EQ(in.warnings[0], "skipped 2 faces with fewer than 3 distinct vertices (first: face 4)");
  EXPECT_EQ(in.warnings[1],
            "skipped 2 faces that would make the mesh non-manifold or inconsistently oriented "
            "(first: face 2)");
  EXPECT_TRUE(in.mesh.is_valid(false));
}

TEST(ReadMesh, MissingFileAndUnknownExtension) {
  TempDir dir;
  const std::string missing = dir.file("nope.off");
  EXPECT_EQ(error_of([&] { read_mesh(missing); }), missing + ": no such file");
  const std::string txt = dir.write("mesh.xyz", "0 0 0\n");
  EXPECT_CONTAINS(error_of([&] { read_mesh(txt); }), txt + ": unknown mesh format '.xyz'");
  const std::string none = dir.write("mesh", "OFF\n");
  EXPECT_CONTAINS(error_of([&] { read_mesh(none); }), none + ": unknown mesh format");
}

TEST(ReadMesh, InvalidFilesNameTheFormat) {
  TempDir dir;
  const std::pair<const char*, const char*> cases[] = {
      {"g.off", "this is not a mesh"},
      {"t.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n"},              // truncated vertices
      {"f.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n"},  // truncated face
      {"g.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n"},
      {"h.ply", "PLY nope\n"},
      {"i.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                "property float z\nend_header\n0 0 0\n1 1\n"},
      {"j.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                "property float z\nend_header\n0 zero 0\n"},
      {"k.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
                "property float y\nproperty float z\nend_header\n\x01\x02"},
      {"g.stl", "not an stl file"},
      {"t.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n"},
  };
  for (const auto& [name, content] : cases) {
    const std::string path = dir.write(name, content);
    const std::string format = std::string(name).substr(2);
    std::string upper = format;
    for (char& c : upper) c = static_cast<char>(std::toupper(c));
    EXPECT_CONTAINS(error_of([&] { read_mesh(path); }), path + ": not a valid " + upper + " file");
  }
}

TEST(ReadMesh, NoVertices) {
  TempDir dir;
  for (const auto& [name, content] :
       std::vector<std::pair<std::string, std::string>>{{"e.off", "OFF\n0 0 0\n"},
                                                        {"e.obj", "# nothing\n"},
                                                        {"e.stl", "solid x\nendsolid x\n"},
                                                        {"e.ply", "ply\nformat ascii 1.0\nelement vertex 0\n"
                                                                  "property float x\nproperty float y\n"
                                                                  "property float z\nend_header\n"}}) {
    const std::string path = dir.write(name, content);
    EXPECT_EQ(error_of([&] { read_mesh(path); }), path + ": no vertices");
  }
}

TEST(ReadMesh, FaceIndexOutOfRangeNamesTheFace) {
  TempDir dir;
  const std::string off = dir.write("o.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
  EXPECT_EQ(error_of([&] { read_mesh(off); }), off + ": face 1 has vertex index 3, out of range [0, 3)");
  const std::string obj = dir.write("o.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n");
  EXPECT_EQ(error_of([&] { read_mesh(obj); }),
            obj + ": face 1 has vertex index 3, out of range [0, 3)");
  const std::string rel = dir.write("r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n");
  EXPECT_CONTAINS(error_of([&] { read_mesh(rel); }), rel + ": face 0 has vertex index -1");
  const std::string ply = dir.write("o.ply", std::string("ply\nformat ascii 1.0\nelement vertex 3\n"
                                                         "property float x\nproperty float y\n"
                                                         "property float z\n") +
                                                 ply_header_tail +
                                                 "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 2 1 -7\n");
  EXPECT_EQ(error_of([&] { read_mesh(ply); }), ply + ": face 1 has vertex index -7, out of range [0, 3)");
  const std::string zero = dir.write("z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  EXPECT_EQ(error_of([&] { read_mesh(zero); }), zero + ":4: bad face vertex '0'");
}

TEST(ReadMesh, NonFiniteCoordinateNamesTheVertex) {
  TempDir dir;
  const std::string obj = dir.write("n.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(error_of([&] { read_mesh(obj); }), obj + ": vertex 1 has a non-finite coordinate");
  const std::string big = dir.write("i.obj", "v 0 0 0\nv 1 0 0\nv 0 1e999 0\n");
  EXPECT_EQ(error_of([&] { read_mesh(big); }), big + ": vertex 2 has a non-finite coordinate");
  // Homogeneous OFF with w = 0 is a point at infinity.
  const std::string off = dir.write("w.off", "4OFF\n3 0 0\n0 0 0 1\n1 0 0 0\n0 1 0 1\n");
  EXPECT_EQ(error_of([&] { read_mesh(off); }), off + ": vertex 1 has a non-finite coordinate");
  Bytes b;
  b.text("ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n");
  b.put(0.f).put(0.f).put(0.f).put(std::numeric_limits<float>::infinity()).put(0.f).put(0.f);
  const std::string ply = dir.write("i.ply", b.str());
  EXPECT_EQ(error_of([&] { read_mesh(ply); }), ply + ": vertex 1 has a non-finite coordinate");
}

TEST(ReadMesh, HugeHeaderCountsDoNotAllocate) {
  TempDir dir;
  const std::string off = dir.write("h.off", "OFF\n2000000000 2000000000 0\n0 0 0\n");
  // Refused against the memory (48 bytes a vertex at least) on machines of
  // less than 96 GB, else against the file.
  const bool small_machine = mrf::memory_budget() < 96'000'000'000;
  EXPECT_CONTAINS(error_of([&] { read_mesh(off); }),
                  small_machine ? off + ": header declares 2000000000 vertices, at least 96 GB" : "cannot read vertex 1");
  const std::string ply = dir.write("h.ply",
                                    "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
                                    "property float x\nproperty float y\nproperty float z\nend_header\n");
  EXPECT_CONTAINS(error_of([&] { read_mesh(ply); }),
                  small_machine ? ply + ": header declares 4000000000 vertices, at least 192 GB" : "bytes after the header");
  const std::string small = dir.write("s.off", "OFF\n20000000 20000000 0\n0 0 0\n");  // fits in memory, not in the file
  EXPECT_CONTAINS(error_of([&] { read_mesh(small); }), "not a valid OFF file (cannot read vertex 1 of 20000000");
  const std::string list = dir.write("l.ply",
                                     "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                     "property float y\nproperty float z\nelement face 1\n"
                                     "property list uint int vertex_indices\nend_header\n"
                                     "0 0 0\n4000000000 0 0\n");
  EXPECT_CONTAINS(error_of([&] { read_mesh(list); }), "bad list size");
}

// Random bytes and truncations of valid files must give an mrf::Error or a
// mesh, never a crash or another exception type.
TEST(ReadMesh, GarbageNeverCrashes) {
  TempDir dir;
  std::mt19937 rng(12345);
  const std::vector<std::pair<std::string, std::string>> seeds{
      {"off", square_off}, {"ply", binary_ply(false)}, {"ply", binary_ply(true)}, {"stl", ascii_stl()},
      {"obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}};
  int meshes = 0, errors = 0;
  for (const auto& [ext, content] : seeds) {
    for (std::size_t cut = 0; cut < content.size(); cut += 3) {
      std::string mutated = content.substr(0, cut);
      if (cut % 2) mutated[cut / 2] = static_cast<char>(rng());
      const std::string path = dir.write("fuzz." + ext, mutated);
      try {
        read_mesh(path);
        ++meshes;
      } catch (const mrf::Error&) {
        ++errors;
      }
    }
    for (int trial = 0; trial < 50; ++trial) {
      std::string noise(rng() % 300, '\0');
      for (char& c : noise) c = static_cast<char>(rng());
      if (trial % 2) noise = content.substr(0, content.size() / 2) + noise;
      const std::string path = dir.write("noise." + ext, noise);
      try {
        read_mesh(path);
        ++meshes;
      } catch (const mrf::Error&) {
        ++errors;
      }
    }
  }
  // Both outcomes occur: truncations past the last needed byte still read.
  EXPECT_GT(errors, 0);
  EXPECT_GT(meshes, 0);
}

}  // namespace
