// SPDX-License-Identifier: GPL-3.0-or-later
// --decision, --confidence and the sampler options of the labelling commands,
// the confidence as the quality of the labelled PLY, and render --colour confidence.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <mrf/mesh/element_attribute.hpp>
#include <mrf/mesh/read_mesh.hpp>

#include "cli_support.hpp"
#include "test_support.hpp"

using namespace mrf;
using mrf::test::q;

namespace {

// The numbers of a file, one per line; fails the test on a line that is not one.
std::vector<double> numbers_of(const std::string& text) {
  std::vector<double> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::size_t used = 0;
    double v = std::nan("");
    try {
      v = std::stod(line, &used);
    } catch (...) {
    }
    EXPECT_EQ(used, line.size()) << "not a number: '" << line << "'";
    out.push_back(v);
  }
  return out;
}

void expect_one_line_failure(const test::Run& r, const std::string& part) {
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
}

}  // namespace

TEST(ConfidenceCli, MpmOnAMeshWritesConfidenceQualityAndReport) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("elephant.off");
  const std::size_t vertices = mesh::read_mesh(mesh).mesh.number_of_vertices();
  const test::Run r = test::run_cli(
      dir, "label " + q(mesh) + " -k 3 -q --decision mpm --burn-in 5 --sample-sweeps 40 --confidence " +
               q(dir / "c.txt") + " --labels " + q(dir / "l.txt") + " -o " + q(dir / "o.ply") + " --report " +
               q(dir / "r.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<double> c = numbers_of(test::read_text(dir / "c.txt"));
  ASSERT_EQ(c.size(), vertices);
  double sum = 0.0;
  std::size_t sure = 0;
  for (const double v : c) {
    EXPECT_GE(v, 1.0 / 3.0 - 1e-6);  // the largest of three marginals
    EXPECT_LE(v, 1.0);
    sum += v, sure += v >= 0.9;
  }
  // The PLY has the same values as its vertex quality, and the labels.
  const mesh::MeshInput back = mesh::read_mesh(dir / "o.ply");
  const Eigen::MatrixXd quality = mesh::element_attribute(back, mesh::SiteKind::vertex, "ply:quality");
  const Eigen::MatrixXd label = mesh::element_attribute(back, mesh::SiteKind::vertex, "ply:label");
  const std::vector<double> labels = numbers_of(test::read_text(dir / "l.txt"));
  ASSERT_EQ(static_cast<std::size_t>(quality.rows()), vertices);
  for (std::size_t v = 0; v < vertices; ++v) {
    EXPECT_NEAR(quality(static_cast<Eigen::Index>(v), 0), c[v], 1e-5);
    EXPECT_EQ(label(static_cast<Eigen::Index>(v), 0), labels[v]);
  }
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "r.json"));
  const nlohmann::json& d = j["decision"];
  EXPECT_EQ(d["method"], "mpm");
  EXPECT_EQ(d["sampler"]["burn_in"], 5);
  EXPECT_EQ(d["sampler"]["samples"], 40);
  EXPECT_EQ(d["sampler"]["sweeps"], 45);
  EXPECT_NEAR(d["confidence"]["mean"].get<double>(), sum / static_cast<double>(vertices), 1e-5);
  EXPECT_NEAR(d["confidence"]["fraction_at_least_0_9"].get<double>(),
              static_cast<double>(sure) / static_cast<double>(vertices), 1e-3);
  EXPECT_GE(j["energy"]["final"].get<double>(), d["map_energy"].get<double>() - 1e-6);  // the MAP is the lowest
  EXPECT_TRUE(j["seconds"].contains("marginals"));
  // The sampled β is the estimate before the island bound raised it.
  EXPECT_NEAR(d["sampler"]["beta"].get<double>() * j["estimation"]["beta_scale"].get<double>(),
              j["parameters"]["beta"].get<double>(), 1e-12);
  EXPECT_GT(d["sampler"]["beta"].get<double>(), 0.0);

  // render --colour confidence draws it; a PLY without quality is refused in one line.
  const test::Run v = test::run_cli(dir, "render " + q(dir / "o.ply") + " -q --colour confidence --size 160x120 -o " +
                                             q(dir / "c.png"));
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "c.png"));
  ASSERT_EQ(test::run_cli(dir, "label " + q(mesh) + " -k 3 -q -o " + q(dir / "plain.ply")).exit_code, 0);
  EXPECT_EQ(test::read_text(dir / "plain.ply").find("quality"), std::string::npos);
  expect_one_line_failure(
      test::run_cli(dir, "render " + q(dir / "plain.ply") + " -q --colour confidence -o " + q(dir / "p.png")),
      "quality");
  EXPECT_FALSE(std::filesystem::exists(dir / "p.png"));
  expect_one_line_failure(test::run_cli(dir, "render " + q(mesh) + " -q --colour confidence --scalar " +
                                                 q(dir / "c.txt") + " -o " + q(dir / "p.png")),
                          "--scalar");
  EXPECT_FALSE(std::filesystem::exists(dir / "p.png"));
}

TEST(ConfidenceCli, FaceSitesHaveFaceQuality) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("elephant.off");
  const test::Run r = test::run_cli(dir, "label " + q(mesh) + " --sites face -k 2 -q --sample-sweeps 20 --confidence " +
                                             q(dir / "c.txt") + " --ascii -o " + q(dir / "f.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string ply = test::read_text(dir / "f.ply");
  const std::size_t face = ply.find("element face"), quality = ply.find("property float quality");
  ASSERT_NE(quality, std::string::npos);
  EXPECT_GT(quality, face);
  const std::vector<double> c = numbers_of(test::read_text(dir / "c.txt"));
  EXPECT_EQ(c.size(), mesh::read_mesh(mesh).mesh.number_of_faces());
  for (const double v : c) EXPECT_TRUE(v >= 0.0 && v <= 1.0) << v;
  const test::Run v = test::run_cli(dir, "render " + q(dir / "f.ply") + " -q --colour confidence --size 80x60 -o " +
                                             q(dir / "f.png"));
  EXPECT_EQ(v.exit_code, 0) << v.err;
}

TEST(ConfidenceCli, GraphConfidenceOfTheMapLabelling) {
  test::TempDir dir;
  const int n = 300;
  std::string cliques, obs;
  test::Normal normal(3);
  for (int s = 0; s < n; ++s) {
    cliques += std::to_string(s) + " " + std::to_string((s + 1) % n) + "\n";
    obs += std::to_string((s < n / 2 ? 0.0 : 1.5) + normal()) + "\n";
  }
  test::write_text(dir / "c.txt", cliques);
  test::write_text(dir / "o.txt", obs);
  const std::string base = "graph --sites 300 --cliques " + q(dir / "c.txt") + " --observations " + q(dir / "o.txt") +
                           " -k 2 -q --labels " + q(dir / "l.txt");
  const test::Run r = test::run_cli(dir, base + " --confidence " + q(dir / "conf.txt") + " --report " + q(dir / "r.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<double> c = numbers_of(test::read_text(dir / "conf.txt"));
  ASSERT_EQ(c.size(), static_cast<std::size_t>(n));
  std::size_t below_half = 0;
  for (const double v : c) {
    EXPECT_TRUE(v >= 0.0 && v <= 1.0) << v;
    below_half += v < 0.5;
  }
  // The MAP labelling is not the argmax of the marginals everywhere, but nearly.
  EXPECT_LT(below_half, static_cast<std::size_t>(n / 10));
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "r.json"));
  EXPECT_EQ(j["decision"]["method"], "map");
  EXPECT_TRUE(j["decision"]["changed_sites"].is_null());
  EXPECT_EQ(j["decision"]["sampler"]["samples"], 200);
  // Without --confidence or mpm nothing is sampled.
  ASSERT_EQ(test::run_cli(dir, base + " --report " + q(dir / "r2.json")).exit_code, 0);
  const nlohmann::json j2 = nlohmann::json::parse(test::read_text(dir / "r2.json"));
  EXPECT_TRUE(j2["decision"]["sampler"].is_null());
  EXPECT_TRUE(j2["decision"]["confidence"].is_null());
}

TEST(ConfidenceCli, BadValuesFailInOneLineWithoutOutputs) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("elephant.off");
  const std::string outputs = " --labels " + q(dir / "l.txt") + " --confidence " + q(dir / "c.txt");
  struct Case {
    std::string args, part;
  };
  for (const Case& c : {Case{"--decision best", "best"},
                        Case{"--sample-sweeps 0", "--sample-sweeps"},
                        Case{"--sample-sweeps -3", "--sample-sweeps"},
                        Case{"--burn-in x", "--burn-in"},
                        Case{"--burn-in 1.5", "--burn-in"}}) {
    expect_one_line_failure(test::run_cli(dir, "label " + q(mesh) + " -k 2 -q " + c.args + outputs), c.part);
    EXPECT_FALSE(std::filesystem::exists(dir / "c.txt")) << c.args;
    EXPECT_FALSE(std::filesystem::exists(dir / "l.txt")) << c.args;
  }
  // The sampler's sweeps without anything sampled have no effect.
  expect_one_line_failure(test::run_cli(dir, "label " + q(mesh) + " -k 2 -q --burn-in 3 --labels " + q(dir / "l.txt")),
                          "--burn-in has no effect");
  EXPECT_FALSE(std::filesystem::exists(dir / "l.txt"));
  // An unwritable confidence file fails before any work.
  expect_one_line_failure(test::run_cli(dir, "label " + q(mesh) + " -k 2 -q --labels " + q(dir / "l.txt") +
                                                 " --confidence " + q(dir / "missing/c.txt")),
                          "missing/c.txt");
  EXPECT_FALSE(std::filesystem::exists(dir / "l.txt"));
  // Batch mode names its outputs itself.
  expect_one_line_failure(test::run_cli(dir, "label " + q(mesh) + " " + q(mesh) + " -k 2 -q --output-dir " +
                                                 q(dir / "out") + " --confidence " + q(dir / "c.txt")),
                          "--confidence");
  EXPECT_FALSE(std::filesystem::exists(dir / "c.txt"));
}

// label --render-confidence draws the confidence of the run as render --colour
// confidence draws it from the PLY that carries it; it samples the marginals
// by itself, and edge sites (no confidence picture) are refused in one line.
TEST(ConfidenceCli, LabelRendersTheConfidence) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("elephant.off");
  const std::string common = "label " + q(mesh) + " -k 3 -q --burn-in 5 --sample-sweeps 40 --render-size 160x120 ";
  const test::Run r = test::run_cli(dir, common + "--confidence " + q(dir / "c.txt") + " -o " + q(dir / "o.ply") +
                                             " --render " + q(dir / "l.png") + " --render-confidence " + q(dir / "a.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const test::Run v = test::run_cli(dir, "render " + q(dir / "o.ply") + " -q --colour confidence --size 160x120 -o " +
                                             q(dir / "b.png"));
  ASSERT_EQ(v.exit_code, 0) << v.err;
  const std::string a = test::read_text(dir / "a.png");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, test::read_text(dir / "b.png"));
  EXPECT_NE(a, test::read_text(dir / "l.png"));  // not the labels' picture
  // Without --confidence the marginals are sampled for the picture alone: the same picture.
  const test::Run alone = test::run_cli(dir, common + "--render-confidence " + q(dir / "alone.png"));
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  EXPECT_EQ(test::read_text(dir / "alone.png"), a);
  expect_one_line_failure(test::run_cli(dir, "label " + q(mesh) + " --sites edge -k 2 -q --render-confidence " +
                                                 q(dir / "e.png")),
                          "--render-confidence draws vertex or face sites");
}
