// SPDX-License-Identifier: GPL-3.0-or-later
// Inputs that the fuzz targets (tests/fuzz/) found to crash a mesh reader or
// hit undefined behaviour, kept byte for byte in tests/data/fuzz/TARGET/.
// Each now gives the mrf::Error named here; in the sanitized run of the tests
// (.ci/sanitize: ASan + UBSan) a regression also shows as a sanitizer report.

#include <mrf/mesh/read_mesh.hpp>
#include <mrf/memory_limit.hpp>

#include <filesystem>

#include <gtest/gtest.h>

#include "io_test_util.hpp"

using namespace mrf::mesh;
using namespace mrf::mesh::io_test;

namespace {

std::string finding(const std::string& target, const std::string& name) {
  return std::string(mrf::test::test_data_dir()) + "/fuzz/" + target + "/" + name;
}

}  // namespace

// fuzz_read_off, first minute: a binary OFF header whose counts made CGAL's
// File_header_OFF compute 2.1 × (vertices + faces) in int (UBSan: 4.7e9 is
// outside the range of int). "OFF BINARY[" is a binary header for CGAL too.
TEST(ReadMeshRegressions, BinaryOffHeaderCountOverflow) {
  const std::string path = finding("read_off", "binary_header_count_overflow.off");
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  // Its counts: 589324576 vertices (at least 28.3 GB: refused against the
  // memory where there is less), 1 face.
  const std::string e = error_of([&] { read_mesh(path); });
  if (mrf::memory_budget() < 28'300'000'000)
    EXPECT_EQ(e.rfind(path + ": header declares 589324576 vertices, at least 28.3 GB; more than the ", 0), 0u) << e;
  else
    EXPECT_EQ(e.rfind(path + ": not a valid OFF file (cannot read vertex ", 0), 0u) << e;
  // The same bytes from memory give the same message.
  EXPECT_EQ(error_of([&] { read_mesh_data(slurp(path), "off", path); }), e);
}

// fuzz_read_off, after the header fix: a face line "3 2 -1 0" made CGAL's
// File_scanner_OFF convert the double -1 to size_t (UBSan: -1 is outside the
// range of unsigned long). The OFF parser is now meshmrf's own.
TEST(ReadMeshRegressions, AsciiOffNegativeFaceEntry) {
  const std::string path = finding("read_off", "ascii_negative_face_index.off");
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  EXPECT_EQ(error_of([&] { read_mesh(path); }),
            path + ": not a valid OFF file (cannot read face 4 of 6: unexpected end of file)");
  // The entry that triggered it, on its own: a negative index names the face.
  EXPECT_EQ(error_of([] { read_mesh_data("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 2 -1 0\n", "off", "n.off"); }),
            "n.off: face 0 has vertex index -1, out of range [0, 3)");
  EXPECT_EQ(error_of([] { read_mesh_data("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-1 2 1 0\n", "off", "n.off"); }),
            "n.off: not a valid OFF file (face 0 of 1: bad vertex count '-1')");
}

// Every kept finding, of every mesh target, through both entry points: an
// mrf::Error or a mesh, never another exception.
TEST(ReadMeshRegressions, EveryFindingIsAnErrorOrAMesh) {
  std::size_t files = 0;
  for (const std::string target : {"read_off", "read_ply", "read_obj", "read_stl"}) {
    const std::filesystem::path folder = std::string(mrf::test::test_data_dir()) + "/fuzz/" + target;
    if (!std::filesystem::exists(folder)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      ++files;
      const std::string path = entry.path().string();
      std::string from_file, from_memory;
      try {
        from_file = std::to_string(read_mesh(path).mesh.number_of_vertices());
      } catch (const mrf::Error& e) {
        from_file = e.what();
      }
      try {
        from_memory = std::to_string(read_mesh_data(slurp(path), target.substr(5), path).mesh.number_of_vertices());
      } catch (const mrf::Error& e) {
        from_memory = e.what();
      }
      EXPECT_EQ(from_file, from_memory) << path;
      EXPECT_EQ(from_file.find('\n'), std::string::npos) << path;
    }
  }
  EXPECT_GE(files, 2u);
}
