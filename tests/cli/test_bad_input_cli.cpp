// SPDX-License-Identifier: GPL-3.0-or-later
// The "Bad input" table of docs/cli.md, row by row, for every command that
// reads the input: each case gives either a correct result (with a warning in
// the report where something was skipped) or exit 1 with one line naming the
// file, line or element, no signal, no output file left, and the inputs
// unchanged. The test names here are the ones the table cites.

#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <mrf/text_io.hpp>

#include "cli_support.hpp"

using namespace mrf;
using test::run_cli;

namespace {

// A mesh as text, written by hand so that every defect can be put in.
struct Mesh {
  std::vector<std::array<double, 3>> v;
  std::vector<std::vector<int>> f;

  std::string off() const {
    std::string s = "OFF\n" + std::to_string(v.size()) + " " + std::to_string(f.size()) + " 0\n";
    for (const auto& p : v) s += number(p[0]) + " " + number(p[1]) + " " + number(p[2]) + "\n";
    for (const auto& face : f) {
      s += std::to_string(face.size());
      for (int i : face) s += " " + std::to_string(i);
      s += "\n";
    }
    return s;
  }
  static std::string number(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", x);
    return b;
  }
};

// A w × h grid of unit squares in the plane z = 0, each split in two
// triangles; vertex (i, j) is j (w + 1) + i. `-a x` gives w + 1 distinct values.
Mesh grid(int w, int h) {
  Mesh m;
  for (int j = 0; j <= h; ++j)
    for (int i = 0; i <= w; ++i) m.v.push_back({double(i), double(j), 0.1 * ((i * 7 + j * 3) % 5)});
  const auto id = [&](int i, int j) { return j * (w + 1) + i; };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      m.f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

using mrf::test::q;

// Every file of the folder with its content.
std::map<std::string, std::string> snapshot(const test::TempDir& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    if (e.is_regular_file()) files[e.path().filename().string()] = test::read_text(e.path().string());
  return files;
}

// Runs `meshmrf ARGS` and expects a clean failure: exit 1, one line on stderr
// containing `needle`, and the folder exactly as before (no output, inputs
// untouched).
void expect_clean_failure(const test::TempDir& dir, const std::string& args, const std::string& needle) {
  const auto before = snapshot(dir);
  const test::Run r = run_cli(dir, args + " -q");
  EXPECT_EQ(r.exit_code, 1) << args << "\nstderr: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\nstderr: " << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\nexpected '" << needle << "' in: " << r.err;
  EXPECT_EQ(snapshot(dir), before) << "output left behind or input changed by: " << args;
}

// Runs `meshmrf label` (or graph/image) with a report and returns the report.
nlohmann::json expect_success(const test::TempDir& dir, const std::string& args) {
  const std::string report = dir / "ok.json";
  const test::Run r = run_cli(dir, args + " -q --report " + q(report));
  EXPECT_EQ(r.exit_code, 0) << args << "\nstderr: " << r.err;
  if (r.exit_code != 0) return {};
  nlohmann::json j = nlohmann::json::parse(test::read_text(report));
  std::filesystem::remove(report);
  return j;
}

bool has_warning(const nlohmann::json& report, const std::string& part) {
  for (const auto& w : report["warnings"])
    if (w.get<std::string>().find(part) != std::string::npos) return true;
  return false;
}

// The three commands that read a mesh, each with an output in dir.
std::vector<std::string> mesh_commands(const test::TempDir& dir, const std::string& mesh) {
  return {"label " + q(mesh) + " -k 2 -a x --labels " + q(dir / "out.txt"),
          "attribute " + q(mesh) + " -o " + q(dir / "out.txt"),
          "render " + q(mesh) + " --scalar " + q(mesh) + " -o " + q(dir / "out.png")};
}

}  // namespace

TEST(BadInputCli, EmptyFiles) {
  test::TempDir dir;
  for (const std::string ext : {"off", "ply", "obj", "stl"}) {
    const std::string mesh = dir.write("empty." + ext, "");
    for (const std::string& cmd : mesh_commands(dir, mesh)) expect_clean_failure(dir, cmd, "empty." + ext + ": ");
  }
  const std::string mesh = dir.write("m.off", grid(3, 3).off());
  dir.write("empty.txt", "");
  expect_clean_failure(dir, "label " + q(mesh) + " -k 2 -a " + q(dir / "empty.txt") + " --labels " + q(dir / "o.txt"),
                       "empty.txt: no data rows");
  expect_clean_failure(dir, "render " + q(mesh) + " --scalar " + q(dir / "empty.txt") + " -o " + q(dir / "o.png"),
                       "empty.txt: no data rows");
  dir.write("obs.txt", "1\n2\n5\n6\n");
  expect_clean_failure(dir, "graph --sites 4 --cliques " + q(dir / "c.txt") + " --observations " + q(dir / "empty.txt") +
                                " -k 2 --labels " + q(dir / "o.txt"),
                       "c.txt");  // the missing clique file is named first
  dir.write("c.txt", "");
  expect_clean_failure(dir, "graph --sites 4 --cliques " + q(dir / "c.txt") + " --observations " + q(dir / "empty.txt") +
                                " -k 2 --labels " + q(dir / "o.txt"),
                       "empty.txt: no data rows");
  // An empty clique file is a graph without cliques: no prior, so the labels
  // follow the observations alone (1, 2 | 5, 6).
  const nlohmann::json j = expect_success(dir, "graph --sites 4 --cliques " + q(dir / "c.txt") + " --observations " +
                                                   q(dir / "obs.txt") + " -k 2");
  EXPECT_EQ(j["label_counts"], (std::vector<int>{2, 2}));
  std::filesystem::remove(dir / "c.txt");
  dir.write("empty.pgm", "");
  expect_clean_failure(dir, "image " + q(dir / "empty.pgm") + " -k 2 -o " + q(dir / "o.pgm"),
                       "empty.pgm: truncated PGM header");
}

TEST(BadInputCli, TruncatedOrGarbageMeshes) {
  test::TempDir dir;
  const std::string off = grid(2, 2).off();
  const std::vector<std::pair<std::string, std::string>> cases{
      {"cut.off", off.substr(0, off.size() / 2)},
      {"junk.off", "\x7f\x45LF\x02\x01 binary junk"},
      {"cut.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                  "property float z\nend_header\n\x01\x02\x03"},
      {"junk.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                   "end_header\nfoo bar baz\n"},
      {"junk.obj", "v 0 0 0\nv 1 0 zero\n"},
      {"cut.obj", "v 0 0 0\nv 1 0 0\nv 0 1"},
      {"cut.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0"},
      {"junk.stl", "not an stl file at all"},
  };
  for (const auto& [name, content] : cases) {
    const std::string mesh = dir.write(name, content);
    // OBJ messages name the line ("cut.obj:3: ..."), the others the record.
    for (const std::string& cmd : mesh_commands(dir, mesh))
      expect_clean_failure(dir, cmd, name + (name.ends_with(".obj") ? ":" : ": not a valid "));
  }
}

TEST(BadInputCli, WrongHeaderCounts) {
  test::TempDir dir;
  Mesh m = grid(2, 2);
  std::string off = m.off();
  // More vertices declared than present: the face lines are read as vertices,
  // then the file ends.
  std::string more = off;
  more.replace(more.find("9 8"), 3, "40 8");
  dir.write("more.off", more);
  // Fewer vertices than present: a vertex line is read as a face.
  dir.write("fewer.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n0.5 0.5 1\n3 0 1 2\n");
  dir.write("huge.off", "OFF\n1000000000000 1 0\n0 0 0\n");
  dir.write("huge.ply", "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n0 0 0\n");
  dir.write("more.ply", "ply\nformat ascii 1.0\nelement vertex 40\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n0 0 0\n1 0 0\n");
  const std::pair<const char*, const char*> cases[] = {
      {"more.off", "more.off: not a valid OFF file (cannot read vertex 17 of 40: unexpected end of file)"},
      {"fewer.off", "fewer.off: not a valid OFF file (face 0 of 1: bad vertex count '0.5')"},
      {"huge.off", "huge.off: header declares 1000000000000 vertices, at least 48 TB; more than the"},
      {"huge.ply", "huge.ply: header declares 1000000000000 vertices, at least 48 TB; more than the"},
      {"more.ply", "more.ply: not a valid PLY file (header declares 40 vertex items"},
  };
  for (const auto& [name, needle] : cases)
    for (const std::string& cmd : mesh_commands(dir, dir / name)) expect_clean_failure(dir, cmd, needle);
  // Fewer faces declared than present: the header wins, with a warning.
  const std::string extra = dir.write("extra.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 3 1\n# c\n3 1 3 2\n");
  const nlohmann::json j = expect_success(dir, "label " + q(extra) + " -k 1");
  EXPECT_TRUE(has_warning(j, "ignored 2 lines after the 1 face the header declares")) << j["warnings"];
}

TEST(BadInputCli, FaceIndexingAMissingVertex) {
  test::TempDir dir;
  Mesh m = grid(2, 2);
  m.f[5][1] = 9;
  const std::string mesh = dir.write("m.off", m.off());
  for (const std::string& cmd : mesh_commands(dir, mesh))
    expect_clean_failure(dir, cmd, "m.off: face 5 has vertex index 9, out of range [0, 9)");
  const std::string obj = dir.write("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n");
  for (const std::string& cmd : mesh_commands(dir, obj))
    expect_clean_failure(dir, cmd, "m.obj: face 0 has vertex index -1, out of range [0, 3)");
}

TEST(BadInputCli, NonManifoldDegenerateAndDuplicatedFacesAreSkippedWithAWarning) {
  test::TempDir dir;
  Mesh m = grid(3, 3);
  const std::size_t faces = m.f.size();
  m.f.push_back(m.f[0]);                              // duplicated face (same orientation)
  m.v.push_back({1, 0, 1});                           // a third face on the edge 0-1: non-manifold edge
  m.f.push_back({0, 1, int(m.v.size()) - 1});
  m.f.push_back({2, 2, 3});                           // repeated vertex
  m.f.push_back({4, 5});                              // two vertices
  const std::string mesh = dir.write("m.off", m.off());
  for (const std::string sites : {"vertex", "face", "edge"}) {
    const std::string attribute = sites == "vertex" ? "x" : sites == "face" ? "area" : "length";
    const nlohmann::json j =
        expect_success(dir, "label " + q(mesh) + " -k 2 -a " + attribute + " --sites " + sites);
    ASSERT_FALSE(j.is_null()) << sites;
    EXPECT_TRUE(has_warning(j, "skipped 2 faces with fewer than 3 distinct vertices (first: face " +
                                   std::to_string(faces + 2) + ")"))
        << j["warnings"];
    EXPECT_TRUE(has_warning(j, "skipped 2 faces that would make the mesh non-manifold or inconsistently oriented "
                               "(first: face " + std::to_string(faces) + ")"))
        << j["warnings"];
    const std::size_t expected_sites = sites == "vertex" ? m.v.size() : sites == "face" ? faces : 33;
    EXPECT_EQ(j["input"]["sites"].get<std::size_t>(), expected_sites) << sites;
  }
  // attribute and render read the same mesh and say so on stderr.
  const test::Run a = run_cli(dir, "attribute " + q(mesh) + " -o " + q(dir / "k.txt"));
  EXPECT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.err.find("warning: skipped 2 faces that would make the mesh non-manifold"), std::string::npos) << a.err;
  EXPECT_EQ(read_matrix_file(dir / "k.txt").rows(), static_cast<Eigen::Index>(m.v.size()));
  const test::Run r = run_cli(dir, "render " + q(mesh) + " --scalar " + q(dir / "k.txt") + " --size 32x32 -o " +
                                       q(dir / "k.png"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: skipped 2 faces with fewer than 3 distinct vertices"), std::string::npos) << r.err;
}

TEST(BadInputCli, NonManifoldVertexAndZeroAreaFacesGiveFiniteResults) {
  test::TempDir dir;
  // Two triangle fans touching at vertex 0 only (a bowtie), and a zero-area
  // triangle with three distinct collinear corners.
  Mesh m;
  m.v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0.5}, {-1, -1, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}};
  m.f = {{0, 1, 2}, {0, 3, 4}, {5, 6, 7}};
  const std::string mesh = dir.write("bowtie.off", m.off());
  for (const std::string spec : {"mean-curvature", "curvature", "curvature:max:0.5", "roughness", "curvature-jet"}) {
    const test::Run r = run_cli(dir, "label " + q(mesh) + " -k 1 -q -a " + spec + " --labels " + q(dir / "l.txt"));
    // Either a labelling of every vertex or a clean error: never a NaN label or a signal.
    ASSERT_LT(r.exit_code, 2) << spec << ": " << r.err;
    if (r.exit_code == 0) {
      const Eigen::MatrixXd l = read_matrix_file(dir / "l.txt");
      EXPECT_EQ(l.rows(), 8) << spec;
      std::filesystem::remove(dir / "l.txt");
    } else {
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      EXPECT_FALSE(std::filesystem::exists(dir / "l.txt"));
    }
  }
  // Geometric attributes are finite on every vertex (attribute files refuse NaN).
  for (const std::string kind : {"curvature", "roughness", "curvature-jet"}) {
    const test::Run a = run_cli(dir, "attribute " + q(mesh) + " -q --kind " + kind + " -o " + q(dir / "k.txt"));
    ASSERT_EQ(a.exit_code, 0) << kind << ": " << a.err;
    EXPECT_EQ(read_matrix_file(dir / "k.txt").rows(), 8) << kind;
  }
  const nlohmann::json j = expect_success(dir, "label " + q(mesh) + " -k 2 -a vertex:x --sites face");
  EXPECT_EQ(j["input"]["sites"], 3);
  EXPECT_EQ(j["regions"]["count"].get<int>(), 3);  // no face shares an edge with another
}

TEST(BadInputCli, IsolatedVerticesAndDisconnectedComponents) {
  test::TempDir dir;
  Mesh m = grid(2, 2);
  const int base = int(m.v.size());
  for (const auto& p : grid(1, 1).v) m.v.push_back({p[0] + 10, p[1], p[2]});  // a second component
  m.f.push_back({base, base + 1, base + 3});
  m.f.push_back({base, base + 3, base + 2});
  m.v.push_back({5, 5, 5});  // isolated
  const std::string mesh = dir.write("m.off", m.off());
  const nlohmann::json j = expect_success(dir, "label " + q(mesh) + " -k 2 --labels " + q(dir / "l.txt") + " -a x");
  EXPECT_EQ(j["input"]["sites"].get<std::size_t>(), m.v.size());
  EXPECT_EQ(read_matrix_file(dir / "l.txt").rows(), static_cast<Eigen::Index>(m.v.size()));
  EXPECT_GE(j["regions"]["count"].get<int>(), 3);  // at least one per component and the isolated vertex
  // The default attribute (mean curvature) is defined at an isolated vertex too.
  expect_success(dir, "label " + q(mesh) + " -k 1");
  const test::Run a = run_cli(dir, "attribute " + q(mesh) + " -q -o " + q(dir / "k.txt"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(read_matrix_file(dir / "k.txt").rows(), static_cast<Eigen::Index>(m.v.size()));
}

TEST(BadInputCli, MeshWithoutFaces) {
  test::TempDir dir;
  Mesh m = grid(2, 2);
  m.f.clear();
  for (auto& p : m.v)
    if (p[0] == 2) p[0] = 10;  // x: three 0, three 1, three 10
  const std::string mesh = dir.write("points.off", m.off());
  // Vertex sites without cliques: the attribute alone decides (x = 0, 1 | 10).
  const nlohmann::json j = expect_success(dir, "label " + q(mesh) + " -k 2 -a x");
  EXPECT_EQ(j["input"]["sites"], 9);
  EXPECT_EQ(j["label_counts"], (std::vector<int>{6, 3}));
  // Face and edge sites: there are none.
  expect_clean_failure(dir, "label " + q(mesh) + " -k 1 --sites face --labels " + q(dir / "o.txt"), "points.off: no faces, so no face sites");
  expect_clean_failure(dir, "label " + q(mesh) + " -k 1 --sites edge --labels " + q(dir / "o.txt"),
                       "points.off: no faces, so no edge sites");
  expect_clean_failure(dir, "label " + q(mesh) + " -k 2 -a x --render " + q(dir / "o.png"),
                       "points.off: no faces to draw for --render");
  expect_clean_failure(dir, "attribute " + q(mesh) + " -o " + q(dir / "o.txt") + " --render " + q(dir / "o.png"),
                       "points.off: no faces to draw for --render");
  // A picture of a mesh without faces would be empty.
  dir.write("v.txt", "1\n2\n3\n4\n5\n6\n7\n8\n9\n");
  expect_clean_failure(dir, "render " + q(mesh) + " --scalar " + q(dir / "v.txt") + " -o " + q(dir / "o.png"),
                       "points.off: no faces to draw");
}

TEST(BadInputCli, NonFiniteAndOverflowingNumbers) {
  test::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> meshes{
      {"nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n"},
      {"inf.off", "OFF\n3 1 0\n0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n"},
      {"big.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                  "end_header\n0 0 0\n1 0 0\n0 1e999 0\n"},
      {"big.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 -1e400 0\n"
                  "endloop\nendfacet\nendsolid t\n"},
  };
  for (const auto& [name, content] : meshes) {
    const std::string mesh = dir.write(name, content);
    const std::string element = name == "big.stl" ? "triangle 0 has a non-finite coordinate"
                                : name == "big.ply" ? "vertex 2 has a non-finite coordinate"
                                                    : "vertex 1 has a non-finite coordinate";
    for (const std::string& cmd : mesh_commands(dir, mesh)) expect_clean_failure(dir, cmd, name + ": " + element);
  }
  const std::string mesh = dir.write("m.off", grid(1, 1).off());
  for (const auto& [value, message] : std::vector<std::pair<std::string, std::string>>{
           {"nan", "NaN or infinite value: 'nan'"}, {"-inf", "NaN or infinite value: '-inf'"},
           {"1e999", "value out of range: '1e999'"}, {"0x1p99999", "not a number"}}) {
    dir.write("a.txt", "1\n2\n" + value + "\n4\n");
    expect_clean_failure(dir, "label " + q(mesh) + " -k 2 -a " + q(dir / "a.txt") + " --labels " + q(dir / "o.txt"),
                         "a.txt:3: " + message);
    expect_clean_failure(dir, "render " + q(mesh) + " --scalar " + q(dir / "a.txt") + " -o " + q(dir / "o.png"),
                         "a.txt:3: " + message);
    dir.write("c.txt", "0 1\n1 2\n2 3\n");
    expect_clean_failure(dir, "graph --sites 4 --cliques " + q(dir / "c.txt") + " --observations " + q(dir / "a.txt") +
                                  " -k 2 --labels " + q(dir / "o.txt"),
                         "a.txt:3: " + message);
  }
}

TEST(BadInputCli, RaggedAttributeRows) {
  test::TempDir dir;
  const std::string mesh = dir.write("m.off", grid(1, 1).off());
  dir.write("r.txt", "1 2\n3 4\n5\n7 8\n");
  dir.write("c.txt", "0 1\n1 2\n2 3\n");
  expect_clean_failure(dir, "label " + q(mesh) + " -k 2 -a " + q(dir / "r.txt") + " --labels " + q(dir / "o.txt"),
                       "r.txt:3: line 3 has 1 columns, expected 2 as on line 1");
  expect_clean_failure(dir, "render " + q(mesh) + " --scalar " + q(dir / "r.txt") + " -o " + q(dir / "o.png"),
                       "r.txt:3: line 3 has 1 columns");
  expect_clean_failure(dir, "graph --sites 4 --cliques " + q(dir / "c.txt") + " --observations " + q(dir / "r.txt") +
                                " -k 2 --labels " + q(dir / "o.txt"),
                       "r.txt:3: line 3 has 1 columns");
  dir.write("e.txt", "1,2\n3,,4\n");
  expect_clean_failure(dir, "label " + q(mesh) + " -k 2 -a " + q(dir / "e.txt") + " --labels " + q(dir / "o.txt"),
                       "e.txt:2: empty field before a comma");
}

TEST(BadInputCli, OneLabelMoreLabelsThanValuesAndConstantAttributes) {
  test::TempDir dir;
  const std::string mesh = dir.write("m.off", grid(3, 3).off());
  // C = 1: every site gets label 0.
  const nlohmann::json one = expect_success(dir, "label " + q(mesh) + " -k 1 --labels " + q(dir / "l.txt"));
  EXPECT_EQ(one["label_counts"], (std::vector<int>{16}));
  EXPECT_EQ(read_matrix_file(dir / "l.txt").maxCoeff(), 0.0);
  // Constant attribute: C = 1 works, C = 2 exceeds the distinct values.
  std::string constant;
  for (int i = 0; i < 16; ++i) constant += "2.5\n";
  dir.write("const.txt", constant);
  expect_success(dir, "label " + q(mesh) + " -k 1 -a " + q(dir / "const.txt"));
  expect_clean_failure(dir, "label " + q(mesh) + " -k 2 -a " + q(dir / "const.txt") + " --labels " + q(dir / "o.txt"),
                       "number of labels 2 exceeds the 1 distinct attribute values");
  // -a x has 4 distinct values on this grid.
  expect_clean_failure(dir, "label " + q(mesh) + " -k 5 -a x --labels " + q(dir / "o.txt"),
                       "number of labels 5 exceeds the 4 distinct attribute values");
  // graph and image, same rules.
  dir.write("c.txt", "0 1\n1 2\n2 3\n");
  dir.write("same.txt", "7\n7\n7\n7\n");
  const nlohmann::json g = expect_success(dir, "graph --sites 4 --cliques " + q(dir / "c.txt") + " --observations " +
                                                   q(dir / "same.txt") + " -k 1");
  EXPECT_EQ(g["label_counts"], (std::vector<int>{4}));
  expect_clean_failure(dir, "graph --sites 4 --cliques " + q(dir / "c.txt") + " --observations " + q(dir / "same.txt") +
                                " -k 2 --labels " + q(dir / "o.txt"),
                       "exceeds the 1 distinct attribute values");
  dir.write("flat.pgm", "P2 3 2 255 9 9 9 9 9 9\n");
  const test::Run img = run_cli(dir, "image " + q(dir / "flat.pgm") + " -k 1 -q -o " + q(dir / "flat-out.pgm"));
  EXPECT_EQ(img.exit_code, 0) << img.err;
  EXPECT_EQ(test::read_text(dir / "flat-out.pgm"), std::string("P5\n3 2\n255\n") + std::string(6, '\0'));
  std::filesystem::remove(dir / "flat-out.pgm");
  expect_clean_failure(dir, "image " + q(dir / "flat.pgm") + " -k 2 -o " + q(dir / "o.pgm"),
                       "exceeds the 1 distinct attribute values");
  // C out of 1..255 is a usage error (CLI11's exit status, 2 or more), no output.
  for (const char* k : {"0", "256", "-1"}) {
    const test::Run r = run_cli(dir, "label " + q(mesh) + " -q -k " + k + " --labels " + q(dir / "o.txt"));
    EXPECT_GE(r.exit_code, 2) << k << ": " << r.err;
    EXPECT_LT(r.exit_code, 128) << k << ": " << r.err;
    EXPECT_NE(r.err.find("-k"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "o.txt"));
  }
}

TEST(BadInputCli, RadiusOutOfRange) {
  test::TempDir dir;
  const std::string mesh = dir.write("m.off", grid(3, 3).off());
  for (const std::string radius : {"-0.1", "-1e300", "11", "1e300", "nan", "inf"})
    expect_clean_failure(dir, "attribute " + q(mesh) + " --radius " + radius + " -o " + q(dir / "o.txt"), "radius");
  for (const std::string spec : {"curvature:max:-0.5", "curvature:max:-1", "roughness::1e300", "curvature-jet:max:nan"})
    expect_clean_failure(dir, "label " + q(mesh) + " -k 2 -a " + spec + " --labels " + q(dir / "o.txt"), spec);
  // Radius 0 is the 1-ring (--radius 0 as KIND:MEASURE:0), and the largest radius, 10 bounding boxes, is allowed.
  for (const std::string radius : {"0", "10"}) {
    const test::Run r = run_cli(dir, "attribute " + q(mesh) + " -q --radius " + radius + " -o " + q(dir / "k.txt"));
    EXPECT_EQ(r.exit_code, 0) << radius << ": " << r.err;
    std::filesystem::remove(dir / "k.txt");
  }
}

TEST(BadInputCli, OutputsInMissingOrReadOnlyFolders) {
  test::TempDir dir;
  const std::string mesh = dir.write("m.off", grid(2, 2).off());
  dir.write("c.txt", "0 1\n1 2\n");
  dir.write("obs.txt", "1\n2\n3\n");
  dir.write("i.pgm", "P2 2 2 9 1 2 3 4\n");
  // As root, folder permissions do not stop writes: /proc takes no new files.
  std::string read_only = "/proc";
  if (::geteuid() != 0) {
    read_only = dir / "ro";
    std::filesystem::create_directory(read_only);
    std::filesystem::permissions(read_only, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  }
  for (const std::string& folder : {dir / "missing", read_only}) {
    const std::string out = folder + "/out";
    for (const std::string& cmd : std::vector<std::string>{
             "label " + q(mesh) + " -k 2 -a x --labels " + q(dir / "l.txt") + " --out " + q(out + ".ply"),
             "label " + q(mesh) + " -k 2 -a x --labels " + q(dir / "l.txt") + " --report " + q(out + ".json"),
             "attribute " + q(mesh) + " -o " + q(out + ".txt"),
             "attribute " + q(mesh) + " -o " + q(dir / "k.txt") + " --render " + q(out + ".png"),
             "render " + q(mesh) + " --scalar " + q(dir / "obs.txt") + " -o " + q(out + ".png"),
             "graph --sites 3 --cliques " + q(dir / "c.txt") + " --observations " + q(dir / "obs.txt") +
                 " -k 2 --labels " + q(out + ".txt"),
             "image " + q(dir / "i.pgm") + " -k 2 --labels " + q(dir / "l.txt") + " -o " + q(out + ".pgm")})
      expect_clean_failure(dir, cmd, out);
  }
}

TEST(BadInputCli, SamePathForInputAndOutput) {
  test::TempDir dir;
  const std::string mesh = dir.write("m.off", grid(2, 2).off());
  std::string values;
  for (int i = 0; i < 9; ++i) values += std::to_string(i) + "\n";
  const std::string attr = dir.write("a.txt", values);
  const std::string cliques = dir.write("c.txt", "0 1\n1 2\n");
  const std::string obs = dir.write("obs.txt", "1\n2\n3\n");
  const std::string pgm = dir.write("i.pgm", "P2 2 2 9 1 2 3 4\n");
  std::filesystem::create_symlink(mesh, dir / "link.off");
  for (const std::string& cmd : std::vector<std::string>{
           "label " + q(mesh) + " -k 2 -a x --out " + q(mesh),
           "label " + q(mesh) + " -k 2 -a x --labels " + q(dir / "link.off"),
           "label " + q(mesh) + " -k 2 -a " + q(attr) + " --regions " + q(attr),
           "label " + q(mesh) + " -k 2 -a x --labels " + q(dir / "x.txt") + " --report " + q(dir / "x.txt"),
           "attribute " + q(mesh) + " -o " + q(mesh),
           "attribute " + q(mesh) + " -o " + q(dir / "./m.off"),
           "render " + q(mesh) + " --scalar " + q(attr) + " -o " + q(attr),
           "graph --sites 3 --cliques " + q(cliques) + " --observations " + q(obs) + " -k 2 --labels " + q(cliques),
           "graph --sites 3 --cliques " + q(cliques) + " --observations " + q(obs) + " -k 2 --report " + q(obs),
           "image " + q(pgm) + " -k 2 -o " + q(pgm)})
    expect_clean_failure(dir, cmd, cmd.find("x.txt") != std::string::npos ? "given for two outputs" : "overwrite the input");
}
