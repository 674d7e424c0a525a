// SPDX-License-Identifier: GPL-3.0-or-later
// read_mesh_data (the in-memory reader behind read_mesh and the fuzz targets),
// the OFF parser's variants and errors, and header counts too large for memory
// or for the file.

#include <mrf/mesh/read_mesh.hpp>
#include <mrf/memory_limit.hpp>

#include <gtest/gtest.h>

#include "io_test_util.hpp"

using namespace mrf::mesh;
using namespace mrf::mesh::io_test;

namespace {

const char* const tetra_off = "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
const char* const tetra_ply =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
const char* const tetra_obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

std::string ascii_stl_triangle() {
  return "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
         "endsolid t\n";
}

}  // namespace

TEST(ReadMeshData, SameResultAsReadingTheFile) {
  TempDir dir;
  for (const auto& [ext, content] : std::vector<std::pair<std::string, std::string>>{
           {"off", tetra_off}, {"ply", tetra_ply}, {"obj", tetra_obj}, {"stl", ascii_stl_triangle()}}) {
    const std::string path = dir.write("m." + ext, content);
    const MeshInput file = read_mesh(path);
    const MeshInput memory = read_mesh_data(content, ext, path);
    EXPECT_EQ(memory.path, path);
    ASSERT_EQ(file.mesh.number_of_vertices(), memory.mesh.number_of_vertices()) << ext;
    EXPECT_EQ(file.mesh.number_of_faces(), memory.mesh.number_of_faces()) << ext;
    for (auto v : file.mesh.vertices()) EXPECT_EQ(file.mesh.point(v), memory.mesh.point(v)) << ext;
    EXPECT_EQ(file.warnings, memory.warnings);
  }
  // The format: with or without the dot, any case.
  EXPECT_EQ(read_mesh_data(tetra_off, ".OFF", "x").mesh.number_of_faces(), 4u);
  EXPECT_EQ(error_of([] { read_mesh_data(tetra_off, "xyz", "name"); }),
            "name: unknown mesh format '.xyz' (known: .off, .ply, .obj, .stl)");
  // Errors name the given name.
  EXPECT_EQ(error_of([] { read_mesh_data("", "off", "in memory"); }),
            "in memory: not a valid OFF file (no OFF keyword, found '')");
}

TEST(ReadMeshData, OffVariants) {
  // Texture coordinates, colours and normals after the point are ignored; n
  // with dimension 3; a comment line between records and after a record.
  const MeshInput st = read_mesh_data("STCNOFF\n3 1 0\n0 0 0 0 0 1 0.1 0.2 1 0 0 1\n# c\n"
                                      "1 0 0 0 0 1 0.1 0.2 0 1 0 1 # tail\n0 2 0 0 0 1 0 0 0 0 1 1\n3 0 1 2\n",
                                      "off", "st.off");
  ASSERT_EQ(st.mesh.number_of_vertices(), 3u);
  EXPECT_EQ(st.mesh.point(SurfaceMesh::Vertex_index(2)), Point(0, 2, 0));
  EXPECT_EQ(st.mesh.number_of_faces(), 1u);
  const MeshInput n = read_mesh_data("nOFF 3\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "off", "n.off");
  EXPECT_EQ(n.mesh.number_of_faces(), 1u);
  EXPECT_CONTAINS(error_of([] { read_mesh_data("nOFF 4\n1 0 0\n0 0 0 0\n", "off", "n4.off"); }),
                  "n4.off: not a valid OFF file (dimension 4; only 3 is supported)");
  // Homogeneous: divided by w.
  const MeshInput h = read_mesh_data("4OFF\n1 0 0\n2 4 6 2\n", "off", "h.off");
  EXPECT_EQ(h.mesh.point(SurfaceMesh::Vertex_index(0)), Point(1, 2, 3));
  // Binary with per-vertex colours (C prefix: a count, then that many floats).
  Bytes b(/*big_endian=*/true);
  b.text("COFF BINARY\n").put<std::int32_t>(3).put<std::int32_t>(1).put<std::int32_t>(0);
  for (int v = 0; v < 3; ++v) {
    b.put(float(v == 1)).put(float(v == 2)).put(0.f);
    b.put<std::int32_t>(3).put(1.f).put(0.f).put(0.f);
  }
  b.put<std::int32_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2).put<std::int32_t>(0);
  const MeshInput c = read_mesh_data(b.str(), "off", "c.off");
  ASSERT_EQ(c.mesh.number_of_vertices(), 3u);
  EXPECT_EQ(c.mesh.point(SurfaceMesh::Vertex_index(2)), Point(0, 1, 0));
  EXPECT_EQ(c.mesh.number_of_faces(), 1u);
}

TEST(ReadMeshData, OffErrorsNameTheRecord) {
  const std::pair<const char*, const char*> cases[] = {
      {"SKEL\n1 0\n0 0 0\n", "(SKEL files are not supported)"},
      {"OFF\nthree 1 0\n", "(header: bad vertex count 'three')"},
      {"OFF\n3 -1 0\n", "(header: bad face count '-1')"},
      {"OFF\n3 1\n", "(header: bad edge count '')"},
      {"OFF\n2 0 0\n0 0 0\n", "(cannot read vertex 1 of 2: unexpected end of file)"},
      {"OFF\n1 0 0\n0 0\n", "(cannot read vertex 0 of 1: 2 numbers, expected 3)"},
      {"OFF\n1 0 0\n0 zero 0\n", "(vertex 0 of 1: not a number: 'zero')"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "(cannot read face 0 of 1: 3 vertices, 2 numbers on its line)"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n", "(face 0 of 1: '1.5' is not a vertex index)"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n", "(face 0 of 1: bad vertex count '-3')"},
      {"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n# only a comment\n", "(cannot read face 1 of 2: unexpected end of file)"},
  };
  for (const auto& [content, why] : cases)
    EXPECT_EQ(error_of([&] { read_mesh_data(content, "off", "e.off"); }), std::string("e.off: not a valid OFF file ") + why)
        << content;
  // Out-of-range and negative indices name the face and the index.
  EXPECT_EQ(error_of([] { read_mesh_data("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "off", "e.off"); }),
            "e.off: face 0 has vertex index -1, out of range [0, 3)");
  EXPECT_EQ(error_of([] { read_mesh_data("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99999999999999999999\n", "off", "e.off"); }),
            "e.off: face 0 has vertex index 9223372036854775807, out of range [0, 3)");
  // Binary: negative counts, too many colour entries, a face past the end.
  Bytes neg(true);
  neg.text("OFF BINARY\n").put<std::int32_t>(-1).put<std::int32_t>(0).put<std::int32_t>(0);
  EXPECT_EQ(error_of([&] { read_mesh_data(neg.str(), "off", "b.off"); }),
            "b.off: not a valid OFF file (header: negative vertex count -1)");
  Bytes face(true);
  face.text("OFF BINARY\n").put<std::int32_t>(1).put<std::int32_t>(1).put<std::int32_t>(0);
  face.put(0.f).put(0.f).put(0.f).put<std::int32_t>(1000000);
  EXPECT_EQ(error_of([&] { read_mesh_data(face.str(), "off", "b.off"); }),
            "b.off: not a valid OFF file (cannot read face 0 of 1: 1000000 vertices, past the end of the file)");
}

// Limits: counts that cannot fit in memory fail before anything is
// allocated, with the count in the message.
TEST(ReadMeshLimits, HeaderClaimingTrillionVerticesFailsBeforeAllocating) {
  TempDir dir;
  const std::string off = dir.write("t.off", "OFF\n1000000000000 1 0\n0 0 0\n");
  const std::string e = error_of([&] { read_mesh(off); });
  EXPECT_EQ(e.rfind(off + ": header declares 1000000000000 vertices, at least 48 TB; more than the ", 0), 0u) << e;
  EXPECT_CONTAINS(e, "B of memory");
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    const std::string ply = dir.write("t.ply", std::string("ply\nformat ") + format +
                                                   " 1.0\nelement vertex 1000000000000\nproperty float x\n"
                                                   "property float y\nproperty float z\nend_header\n0 0 0\n");
    EXPECT_EQ(error_of([&] { read_mesh(ply); }).rfind(ply + ": header declares 1000000000000 vertices, at least 48 TB", 0),
              0u)
        << format;
  }
  const std::string faces = dir.write("f.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                               "property float y\nproperty float z\nelement face 1000000000000\n"
                                               "property list uchar int vertex_indices\nend_header\n0 0 0\n");
  EXPECT_CONTAINS(error_of([&] { read_mesh(faces); }), faces + ": header declares 1000000000000 faces, at least 24 TB");
  // Binary OFF counts are 32-bit: the largest is still refused.
  Bytes b(true);
  b.text("OFF BINARY\n").put<std::int32_t>(2147483647).put<std::int32_t>(0).put<std::int32_t>(0);
  if (mrf::memory_budget() < 103'000'000'000)
    EXPECT_CONTAINS(error_of([&] { read_mesh_data(b.str(), "off", "b.off"); }),
                    "b.off: header declares 2147483647 vertices, at least 103 GB; more than the");
}

TEST(ReadMeshLimits, PlyCountsBeyondTheFileFailBeforeReading) {
  // 1000 vertices of 3 binary floats need 12000 bytes; 12 follow the header.
  Bytes b;
  b.text("ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n");
  b.put(0.f).put(0.f).put(0.f);
  EXPECT_EQ(error_of([&] { read_mesh_data(b.str(), "ply", "b.ply"); }),
            "b.ply: not a valid PLY file (header declares 1000 vertex items, more than the 12 bytes after the "
            "header can hold)");
  // ASCII: 2 vertices need at least 11 bytes ("0 0 0 0 0 0"); the last value
  // needs no separator after it.
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                             "property float z\nend_header\n";
  EXPECT_EQ(read_mesh_data(header + "0 0 0 1 1 1", "ply", "a.ply").mesh.number_of_vertices(), 2u);
  EXPECT_CONTAINS(error_of([&] { read_mesh_data(header + "0 0 0 1 1", "ply", "a.ply"); }),
                  "header declares 2 vertex items, more than the 9 bytes");
  // Elements without properties take no bytes, whatever their count.
  EXPECT_EQ(read_mesh_data("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                           "property float z\nelement nothing 99999999999\nend_header\n0 0 0\n",
                           "ply", "e.ply")
                .mesh.number_of_vertices(),
            1u);
}
