// SPDX-License-Identifier: GPL-3.0-or-later
// --weights of `meshmrf label`, `graph` and `image` end to end.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <mrf/mesh/clique_weights.hpp>
#include <mrf/mesh/generate.hpp>
#include <mrf/pgm.hpp>

#include "cli_support.hpp"

using namespace mrf;
using test::q;

namespace {

// An OFF file of a triangle mesh, vertices and faces in index order.
std::string write_off(const test::TempDir& dir, const std::string& name, const mesh::SurfaceMesh& m) {
  std::ofstream out(dir / name);
  out.precision(17);
  out << "OFF\n" << m.number_of_vertices() << " " << m.number_of_faces() << " 0\n";
  for (const auto v : m.vertices()) out << m.point(v) << "\n";
  for (const auto f : m.faces()) {
    out << "3";
    for (const auto v : m.vertices_around_face(m.halfedge(f))) out << " " << v.idx();
    out << "\n";
  }
  return dir / name;
}

nlohmann::json report(const test::TempDir& dir) { return nlohmann::json::parse(test::read_text(dir / "r.json")); }

}  // namespace

TEST(WeightsCli, DihedralReportsItsSpreadAndAFileOfTheSameWeightsLabelsTheSame) {
  test::TempDir dir;
  const int n = 4;
  const mesh::SurfaceMesh m = mesh::l_prism(n);
  const std::string off = write_off(dir, "l.off", m);
  const std::string common = "label " + q(off) + " -k 2 --sites face -a vertex:x -q --report " + q(dir / "r.json");
  const test::Run r = test::run_cli(dir, common + " --weights dihedral --labels " + q(dir / "d.txt"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json w = report(dir)["clique_weights"];
  // Face pairs of the L prism (DihedralWeights.LPrismFacePairsByHand): 28n² − n
  // axis edges at 3/(2 + √2), 14n² diagonals at √2 times that, n concave ones at e⁻³ times.
  const double axis = 3 / (2 + std::sqrt(2.0));
  EXPECT_EQ(w["scheme"], "dihedral");
  EXPECT_NEAR(w["min"].get<double>(), axis * std::exp(-3.0), 1e-9);
  EXPECT_NEAR(w["median"].get<double>(), axis, 1e-9);
  EXPECT_NEAR(w["max"].get<double>(), std::sqrt(2.0) * axis, 1e-9);
  EXPECT_NEAR(w["concave_angle"].get<double>(), M_PI / 6, 1e-12);

  // The same weights from a file, one per line (face sites: pairs only).
  std::string text = "# dihedral weights of l.off's face pairs\n";
  char buf[32];
  for (const double x : mesh::dihedral_weights(m, mesh::SiteKind::face).pairs) {
    std::snprintf(buf, sizeof buf, "%.17g\n", x);
    text += buf;
  }
  const std::string file = dir.write("w.txt", text);
  const test::Run f = test::run_cli(dir, common + " --weights " + q(file) + " --labels " + q(dir / "f.txt"));
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_EQ(test::read_text(dir / "f.txt"), test::read_text(dir / "d.txt"));
  EXPECT_EQ(report(dir)["clique_weights"]["scheme"], "file");
  EXPECT_EQ(report(dir)["clique_weights"]["file"], file);
}

TEST(WeightsCli, EverySchemeOnEverySiteKindAndUniformIsTheDefault) {
  test::TempDir dir;
  const std::string off = write_off(dir, "d.off", mesh::dumbbell(1.0, 0.4, 1.0, 16, 6));
  for (const std::string sites : {"vertex", "edge", "face"}) {
    const std::string common = "label " + q(off) + " -k 2 -q --sites " + sites + " --report " + q(dir / "r.json");
    const test::Run plain = test::run_cli(dir, common + " --labels " + q(dir / "plain.txt"));
    ASSERT_EQ(plain.exit_code, 0) << plain.err;
    EXPECT_FALSE(report(dir).contains("clique_weights")) << sites;
    const test::Run uniform = test::run_cli(dir, common + " --weights uniform --labels " + q(dir / "uniform.txt"));
    ASSERT_EQ(uniform.exit_code, 0) << uniform.err;
    EXPECT_EQ(test::read_text(dir / "uniform.txt"), test::read_text(dir / "plain.txt")) << sites;
    for (const std::string scheme : {"dihedral", "contrast"}) {
      const test::Run r = test::run_cli(dir, common + " --weights " + scheme);
      ASSERT_EQ(r.exit_code, 0) << sites << " " << scheme << ": " << r.err;
      const nlohmann::json w = report(dir)["clique_weights"];
      EXPECT_EQ(w["scheme"], scheme);
      EXPECT_LE(w["min"].get<double>(), w["median"].get<double>());
      EXPECT_LE(w["median"].get<double>(), w["max"].get<double>());
      EXPECT_GE(w["min"].get<double>(), 0.0);
      if (scheme == "contrast") EXPECT_GT(w["sigma"].get<double>(), 0.0);
    }
  }
}

TEST(WeightsCli, BadWeightsFailOnOneLineWithoutOutput) {
  test::TempDir dir;
  const std::string off = write_off(dir, "l.off", mesh::l_prism(1));  // 42 face pairs
  const std::string common = "label " + q(off) + " -k 2 -q --sites face --labels " + q(dir / "out.txt");
  const auto error = [&](const std::string& weights) {
    const test::Run r = test::run_cli(dir, common + " --weights " + weights);
    EXPECT_EQ(r.exit_code, 1) << weights;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.txt")) << weights;
    EXPECT_EQ(r.err.find("meshmrf: error: "), 0u) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    return r.err;
  };
  EXPECT_NE(error("nosuch").find("--weights nosuch: no such file, and not uniform, dihedral or contrast"),
            std::string::npos);
  std::string rows;
  for (int k = 0; k < 41; ++k) rows += "1\n";
  EXPECT_NE(error(q(dir.write("short.txt", rows))).find("short.txt: 41 rows, expected 42"), std::string::npos);
  EXPECT_NE(error(q(dir.write("neg.txt", rows + "-2\n"))).find("neg.txt:42: weight -2 is negative"),
            std::string::npos);
  EXPECT_NE(error(q(dir.write("nan.txt", "nan\n" + rows))).find("nan.txt:1:"), std::string::npos);
  // A file is one mesh's: refused in batch mode.
  const test::Run batch = test::run_cli(dir, "label " + q(off) + " " + q(off) + " -k 2 -q --output-dir " +
                                                 q(dir / "batch") + " --weights " + q(dir / "short.txt"));
  EXPECT_EQ(batch.exit_code, 1);
  EXPECT_NE(batch.err.find("not a batch"), std::string::npos) << batch.err;
}

TEST(WeightsCli, GraphAndImageTakeContrastAndFilesButNotDihedral) {
  test::TempDir dir;
  // A path of 6 sites, a jump between 2 and 3.
  const std::string cliques = dir.write("c.txt", "0 1\n1 2\n2 3\n3 4\n4 5\n");
  const std::string obs = dir.write("o.txt", "0\n0.1\n0\n5\n5.1\n5\n");
  const std::string common = "graph --sites 6 --cliques " + q(cliques) + " --observations " + q(obs) +
                             " -k 2 -q --report " + q(dir / "r.json");
  const test::Run c = test::run_cli(dir, common + " --weights contrast");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json w = report(dir)["clique_weights"];
  EXPECT_EQ(w["scheme"], "contrast");
  // d² = 0.01, 0.01, 25, 0.01, 0.01: σ² = 5.004 / 5, the jump at exp(−25 / 2σ²).
  const double sigma2 = (4 * 0.01 + 25.0) / 5;
  EXPECT_NEAR(w["sigma"].get<double>(), std::sqrt(sigma2), 1e-4);
  EXPECT_NEAR(w["min"].get<double>(), std::exp(-25.0 / (2 * sigma2)), 1e-4);
  const test::Run f = test::run_cli(dir, common + " --weights " + q(dir.write("w.txt", "1\n1\n0.5\n1\n1\n")));
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_EQ(report(dir)["clique_weights"]["median"], 1.0);
  const test::Run d = test::run_cli(dir, common + " --weights dihedral");
  EXPECT_EQ(d.exit_code, 1);
  EXPECT_NE(d.err.find("--weights dihedral needs a mesh"), std::string::npos) << d.err;

  GreyImage img{8, 4, 255, std::vector<std::uint16_t>(32)};
  for (std::size_t i = 0; i < 32; ++i) img.pixels[i] = i % 8 < 5 ? 40 : 200;
  write_pgm(dir / "in.pgm", img);
  const test::Run i = test::run_cli(dir, "image " + q(dir / "in.pgm") + " -k 2 -q --weights contrast --report " +
                                             q(dir / "r.json"));
  ASSERT_EQ(i.exit_code, 0) << i.err;
  EXPECT_EQ(report(dir)["clique_weights"]["scheme"], "contrast");
  // 4 of the 52 pairs differ by 160: σ² = 4 · 160² / 52, their weight exp(−26 / 4).
  EXPECT_NEAR(report(dir)["clique_weights"]["min"].get<double>(), std::exp(-6.5), 1e-9);
  EXPECT_EQ(report(dir)["clique_weights"]["max"].get<double>(), 1.0);
}
