// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mesh/read_mesh.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include <mrf/error.hpp>

using namespace mrf::mesh;

namespace {

// A square of two triangles, a degenerate face and a third triangle that
// would make the edge 0-2 non-manifold.
const std::vector<double> points = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1};
const std::vector<std::int64_t> faces = {0, 1, 2, 0, 2, 3, 1, 1, 2, 0, 2, 4, 2, 0, 4};
const std::string off = "OFF\n5 5 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n"
                        "3 0 1 2\n3 0 2 3\n3 1 1 2\n3 0 2 4\n3 2 0 4\n";

void expect_same(const MeshInput& a, const MeshInput& b) {
  ASSERT_EQ(a.mesh.number_of_vertices(), b.mesh.number_of_vertices());
  ASSERT_EQ(a.mesh.number_of_faces(), b.mesh.number_of_faces());
  for (const auto v : a.mesh.vertices()) EXPECT_EQ(a.mesh.point(v), b.mesh.point(v));
  for (const auto f : a.mesh.faces()) {
    std::vector<std::uint32_t> fa, fb;
    for (const auto v : vertices_around_face(a.mesh.halfedge(f), a.mesh)) fa.push_back(v.idx());
    for (const auto v : vertices_around_face(b.mesh.halfedge(f), b.mesh)) fb.push_back(v.idx());
    EXPECT_EQ(fa, fb);
  }
  ASSERT_EQ(a.skipped_faces.size(), b.skipped_faces.size());
  for (std::size_t i = 0; i < a.skipped_faces.size(); ++i) {
    EXPECT_EQ(a.skipped_faces[i].index, b.skipped_faces[i].index);
    EXPECT_EQ(a.skipped_faces[i].vertices, b.skipped_faces[i].vertices);
  }
  EXPECT_EQ(a.warnings, b.warnings);
}

}  // namespace

TEST(MeshFromArrays, SameMeshAsTheFileWithTheseRows) {
  const MeshInput file = read_mesh_data(off, "off", "m");
  ASSERT_GE(file.skipped_faces.size(), 2u);  // the degenerate face and a non-manifold one
  expect_same(mesh_from_arrays(points, faces, 3, "m"), file);
  const std::vector<std::int32_t> faces32(faces.begin(), faces.end());
  expect_same(mesh_from_arrays(points, faces32, 3, "m"), file);
}

TEST(MeshFromArrays, BadArraysNameTheElement) {
  std::vector<double> nan = points;
  nan[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(
      {
        try {
          mesh_from_arrays(nan, faces, 3, "V");
        } catch (const mrf::Error& e) {
          EXPECT_STREQ(e.what(), "V: vertex 2 has a non-finite coordinate");
          throw;
        }
      },
      mrf::Error);
  std::vector<std::int64_t> out = faces;
  out[4] = 5;
  EXPECT_THROW(
      {
        try {
          mesh_from_arrays(points, out, 3, "V");
        } catch (const mrf::Error& e) {
          EXPECT_STREQ(e.what(), "V: face 1 has vertex index 5, out of range [0, 5)");
          throw;
        }
      },
      mrf::Error);
  EXPECT_THROW(mesh_from_arrays({}, std::vector<std::int64_t>{}, 3, "V"), mrf::Error);
}
