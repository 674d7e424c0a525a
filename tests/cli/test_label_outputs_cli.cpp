// SPDX-License-Identifier: GPL-3.0-or-later
// `label` outputs of a mesh with skipped faces (one line per input element,
// -1 where there is no site, the indices in the report) and the format of -o
// (by extension or --out-format; anything else refused before any work).

#include <algorithm>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <mrf/mesh/palette.hpp>
#include <mrf/mesh/read_mesh.hpp>

#include "cli_support.hpp"

using namespace mrf;

namespace {

using mrf::test::q;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Six vertices, five faces: face 2 has a repeated vertex, face 3 is a third
// face on the edge 0-2; the mesh keeps faces 0, 1, 4. Input edges (pairs over
// all five faces, sorted): 01 02 03 04 12 15 23 24 25, of which 04 and 24
// (3 and 7) lie in the skipped face 3 only.
const char* const five_faces_off =
    "OFF\n6 5 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n2 0.5 0\n"
    "3 0 1 2\n3 0 2 3\n3 1 1 2\n3 0 2 4\n3 2 1 5\n";

// A 4 x 4 grid of squares split in triangles, z varying: 25 vertices, 32 faces.
std::string grid_off() {
  std::string s = "OFF\n25 32 0\n";
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 4; ++i) s += std::to_string(i) + " " + std::to_string(j) + " " + std::to_string((i * 3 + j) % 4) + "\n";
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const int a = j * 5 + i;
      s += "3 " + std::to_string(a) + " " + std::to_string(a + 1) + " " + std::to_string(a + 6) + "\n";
      s += "3 " + std::to_string(a) + " " + std::to_string(a + 6) + " " + std::to_string(a + 5) + "\n";
    }
  return s;
}

std::vector<std::vector<std::uint32_t>> faces_of(const mesh::SurfaceMesh& m) {
  std::vector<std::vector<std::uint32_t>> out;
  for (const auto f : m.faces()) {
    std::vector<std::uint32_t> c;
    for (const auto v : m.vertices_around_face(m.halfedge(f))) c.push_back(v.idx());
    out.push_back(c);
  }
  return out;
}

}  // namespace

TEST(SkippedFacesCli, EveryOutputHasOneLinePerInputElement) {
  test::TempDir dir;
  const std::string mesh = dir.write("five.off", five_faces_off);
  struct Case {
    std::string sites, attribute;
    std::vector<std::string> lines;  // labels with -k 1: 0 where there is a site
  };
  for (const Case& c : {Case{"face", "area", {"0", "0", "-1", "-1", "0"}},
                        Case{"edge", "length", {"0", "0", "0", "-1", "0", "0", "0", "-1", "0"}},
                        Case{"vertex", "x", {"0", "0", "0", "0", "0", "0"}}}) {
    const test::Run r = test::run_cli(dir, "label " + q(mesh) + " -k 1 -q --sites " + c.sites + " -a " + c.attribute +
                                               " --labels " + q(dir / "l.txt") + " --regions " + q(dir / "r.txt") +
                                               " --report " + q(dir / "r.json") + " --ascii -o " + q(dir / "o.ply"));
    ASSERT_EQ(r.exit_code, 0) << c.sites << ": " << r.err;
    EXPECT_EQ(lines_of(test::read_text(dir / "l.txt")), c.lines) << c.sites;
    const std::vector<std::string> regions = lines_of(test::read_text(dir / "r.txt"));
    ASSERT_EQ(regions.size(), c.lines.size()) << c.sites;
    for (std::size_t j = 0; j < regions.size(); ++j) EXPECT_EQ(regions[j] == "-1", c.lines[j] == "-1") << c.sites << j;
    const nlohmann::json report = nlohmann::json::parse(test::read_text(dir / "r.json"));
    EXPECT_EQ(report["skipped"]["faces"], (std::vector<int>{2, 3})) << c.sites;
    EXPECT_EQ(report["skipped"]["edges"], (std::vector<int>{3, 7})) << c.sites;
    // The PLY keeps every input face, in file order.
    const std::string ply = test::read_text(dir / "o.ply");
    EXPECT_NE(ply.find("element face 5\n"), std::string::npos) << c.sites;
    EXPECT_NE(ply.find("\n3 1 1 2"), std::string::npos) << c.sites;
    EXPECT_NE(ply.find("\n3 0 2 4"), std::string::npos) << c.sites;
    if (c.sites == "edge") EXPECT_NE(ply.find("element edge 9\n"), std::string::npos);
  }
}

TEST(OutputFormatCli, EachFormatReadsBackWithItsColours) {
  test::TempDir dir;
  const std::string mesh = dir.write("grid.off", grid_off());
  const mesh::MeshInput in = mesh::read_mesh(mesh);
  for (const std::string sites : {"vertex", "face"})
    for (const std::string ext : {"ply", "off", "obj", "OBJ"}) {
      const std::string out = dir / ("out." + ext);
      const test::Run r = test::run_cli(dir, "label " + q(mesh) + " -k 2 -q -a " + (sites == "vertex" ? "z" : "area") +
                                                 " --sites " + sites + " --labels " + q(dir / "l.txt") + " -o " + q(out));
      ASSERT_EQ(r.exit_code, 0) << r.err;
      const mesh::MeshInput back = mesh::read_mesh(out);
      ASSERT_EQ(back.mesh.number_of_vertices(), in.mesh.number_of_vertices()) << out;
      for (const auto v : in.mesh.vertices()) EXPECT_EQ(back.mesh.point(v), in.mesh.point(v)) << out;
      EXPECT_EQ(faces_of(back.mesh), faces_of(in.mesh)) << out;
      std::vector<int> labels;
      for (const std::string& l : lines_of(test::read_text(dir / "l.txt"))) labels.push_back(std::stoi(l));
      const std::string text = test::read_text(out);
      // The colour of the first element of each kind, as the format spells it.
      const auto rgb = mesh::label_colour(static_cast<unsigned>(labels[0]));
      const std::string ints = std::to_string(rgb[0]) + " " + std::to_string(rgb[1]) + " " + std::to_string(rgb[2]);
      if (ext == "ply") {
        EXPECT_EQ(text.substr(0, 4), "ply\n");
        EXPECT_NE(text.find("property uchar red"), std::string::npos);
      } else if (ext == "off") {
        EXPECT_EQ(lines_of(text)[0], sites == "vertex" ? "COFF" : "OFF");
        const std::string line = lines_of(text)[2 + (sites == "vertex" ? 0 : 25)];
        EXPECT_NE(line.find(" " + ints + (sites == "vertex" ? " 255" : "")), std::string::npos) << line;
      } else {
        EXPECT_EQ(text.substr(0, 9), "# meshmrf");
        if (sites == "face") EXPECT_NE(text.find("usemtl label_" + std::to_string(labels[0]) + "\nf 1 2 7\n"), std::string::npos);
        else {
          std::size_t coloured = 0;  // "v x y z r g b"
          for (const std::string& l : lines_of(text)) coloured += l.starts_with("v ") && std::count(l.begin(), l.end(), ' ') == 6;
          EXPECT_EQ(coloured, 25u);
        }
      }
    }
  // --out-format wins over the extension.
  const test::Run r = test::run_cli(dir, "label " + q(mesh) + " -k 2 -q -a z --out-format off -o " + q(dir / "x.dat"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::read_text(dir / "x.dat").substr(0, 5), "COFF\n");
}

TEST(OutputFormatCli, AnyOtherExtensionIsRefusedBeforeAnyWork) {
  test::TempDir dir;
  const std::string mesh = dir.write("grid.off", grid_off());
  for (const std::string& input : {mesh, dir / "missing.off"}) {
    const test::Run r = test::run_cli(dir, "label " + q(input) + " -k 2 -q -a z --labels " + q(dir / "l.txt") +
                                               " -o " + q(dir / "x.txt"));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("meshmrf: error: -o " + (dir / "x.txt") + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(".ply, .off, .obj"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.txt"));
    EXPECT_FALSE(std::filesystem::exists(dir / "l.txt"));
  }
}
