// SPDX-License-Identifier: GPL-3.0-or-later
// End-to-end runs of `meshmrf label` on a real mesh, and its failures.

#include <algorithm>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/vertex_attribute.hpp>
#include <mrf/text_io.hpp>

#include "cli_support.hpp"

using namespace mrf;
using test::run_cli;

TEST(LabelCli, DinoEndToEnd) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("dino.off");
  const test::Run r = run_cli(dir, "label '" + mesh + "' -k 2 --seed 3 --out '" + (dir / "out.ply") + "' --labels '" +
                                       (dir / "labels.txt") + "' --report '" + (dir / "report.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("meshmrf: exact\n"), std::string::npos) << r.err;  // the optimizer -k 2 runs

  // Labels: one integer per line, one line per vertex, each in [0, 2).
  const Eigen::MatrixXd labels = read_matrix_file(dir / "labels.txt");
  ASSERT_EQ(labels.rows(), 3916);
  ASSERT_EQ(labels.cols(), 1);
  EXPECT_GE(labels.minCoeff(), 0.0);
  EXPECT_LE(labels.maxCoeff(), 1.0);

  // The PLY reads back with the same vertices and the same labels.
  const mesh::MeshInput out = mesh::read_mesh(dir / "out.ply");
  ASSERT_EQ(out.mesh.number_of_vertices(), 3916u);
  EXPECT_EQ(out.mesh.number_of_faces(), 7828u);
  const Eigen::MatrixXd ply_labels = mesh::vertex_attribute(out, "ply:label");
  EXPECT_EQ(ply_labels, labels);

  // Report: the documented keys, consistent with the other outputs.
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "report.json"));
  for (const char* key : {"input", "labels", "seed", "observation_energy", "parameters", "energy", "label_counts",
                          "seconds", "warnings"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["input"]["sites"], 3916);
  EXPECT_EQ(j["input"]["site_kind"], "vertex");
  EXPECT_EQ(j["labels"], 2);
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["observation_energy"], "nll");
  EXPECT_EQ(j["parameters"]["alpha"].size(), 2u);
  EXPECT_EQ(j["parameters"]["mean"].size(), 2u);
  EXPECT_EQ(j["parameters"]["covariance"][1].size(), 1u);
  EXPECT_EQ(j["optimizer"], "exact");  // the default for C = 2
  EXPECT_EQ(j["preset"], "default");
  EXPECT_GE(j["energy"]["trace"].size(), 1u);
  EXPECT_LT(j["energy"]["final"].get<double>(), j["energy"]["kmeans"].get<double>());
  for (const char* key : {"read", "attribute", "kmeans", "filter", "estimate", "anneal", "write", "total"})
    EXPECT_TRUE(j["seconds"].contains(key)) << key;
  const auto counts = j["label_counts"].get<std::vector<std::size_t>>();
  ASSERT_EQ(counts.size(), 2u);
  EXPECT_EQ(counts[0] + counts[1], 3916u);
  EXPECT_EQ(static_cast<double>(counts[1]), labels.sum());
  EXPECT_EQ(dir.count(), 3u);  // no temporary file left

  // Same seed, same labels.
  const test::Run again = run_cli(dir, "label '" + mesh + "' -k 2 --seed 3 -q --labels '" + (dir / "again.txt") + "'");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_TRUE(again.err.empty()) << again.err;  // --quiet
  EXPECT_EQ(test::read_text(dir / "again.txt"), test::read_text(dir / "labels.txt"));
}

TEST(LabelCli, PaperPresetAndOverrides) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("dino.off");
  test::Run r = run_cli(dir, "label '" + mesh + "' -k 2 -q --preset paper --report '" + (dir / "p.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "p.json"));
  EXPECT_EQ(j["preset"], "paper");
  EXPECT_EQ(j["optimizer"], "anneal");
  EXPECT_FALSE(j["polish"].get<bool>());
  EXPECT_EQ(j["observation_energy"], "paper");
  EXPECT_EQ(j["estimation"]["strategy"], "paper");
  EXPECT_EQ(j["energy"]["trace"].size(), 50u);
  EXPECT_DOUBLE_EQ(j["anneal"]["t1"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(j["anneal"]["cooling"].get<double>(), 0.97);
  // Explicit options win over the preset.
  r = run_cli(dir, "label '" + mesh + "' -k 2 -q --preset paper --observation nll --polish --report '" +
                       (dir / "q.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(test::read_text(dir / "q.json"));
  EXPECT_EQ(j["observation_energy"], "nll");
  EXPECT_TRUE(j["polish"].get<bool>());
  EXPECT_EQ(j["optimizer"], "anneal");
  // C = 3 by default: alpha-expansion.
  r = run_cli(dir, "label '" + mesh + "' -k 3 -q --report '" + (dir / "e.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(test::read_text(dir / "e.json"))["optimizer"], "expansion");
}

TEST(LabelCli, AttributeFileAndPaperConvention) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("elephant.off");
  const mesh::MeshInput in = mesh::read_mesh(mesh);
  // Attribute = height, as a text file with a comment line.
  std::ofstream(dir / "z.txt") << "# height\n";
  {
    std::ofstream f(dir / "z.txt", std::ios::app);
    for (auto v : in.mesh.vertices()) f << in.mesh.point(v).z() << "\n";
  }
  const test::Run r = run_cli(dir, "label '" + mesh + "' -k 3 --attribute '" + (dir / "z.txt") +
                                       "' --observation paper --beta 0.5 --report '" + (dir / "r.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "r.json"));
  EXPECT_EQ(j["observation_energy"], "paper");
  EXPECT_EQ(j["parameters"]["beta"], 0.5);
  // Labels are ordered by mean height.
  const auto mean = j["parameters"]["mean"];
  EXPECT_LT(mean[0][0].get<double>(), mean[1][0].get<double>());
  EXPECT_LT(mean[1][0].get<double>(), mean[2][0].get<double>());
}

TEST(LabelCli, OptimizersAndCertificate) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("dino.off");
  double exact_final = 0.0;
  for (const char* opt : {"exact", "anneal"}) {
    const std::string report = dir / (std::string(opt) + ".json");
    const test::Run r = run_cli(dir, "label '" + mesh + "' -k 2 -q --certify --optimizer " + opt + " --report '" +
                                         report + "'" + (std::string(opt) == "anneal" ? " --polish" : ""));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(test::read_text(report));
    EXPECT_EQ(j["optimizer"], opt);
    const double final_u = j["energy"]["final"], optimum = j["energy"]["optimum"], gap = j["energy"]["gap"];
    EXPECT_GE(final_u, optimum - 1e-9 * std::abs(optimum));
    EXPECT_NEAR(gap, (final_u - optimum) / std::abs(final_u), 1e-12);
    EXPECT_EQ(j["energy"]["lower_bound"].get<double>(), optimum);
    if (std::string(opt) == "exact") {
      EXPECT_DOUBLE_EQ(gap, 0.0);
      exact_final = final_u;
    } else {
      EXPECT_DOUBLE_EQ(optimum, exact_final);  // same model, same minimum
      EXPECT_TRUE(j["polish"].get<bool>());
    }
  }
}

namespace {

// Every failing run must exit non-zero, say why in one line naming what is at
// fault, and leave no output file behind.
void expect_clean_failure(const test::TempDir& dir, const std::string& args, const std::string& needle) {
  const std::size_t before = dir.count();
  const test::Run r = run_cli(dir, args + " --out '" + (dir / "o.ply") + "' --labels '" + (dir / "o.txt") +
                                       "' --report '" + (dir / "o.json") + "'");
  EXPECT_NE(r.exit_code, 0) << args;
  EXPECT_LT(r.exit_code, 128) << "killed by a signal: " << args;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr: " << r.err;
  EXPECT_EQ(dir.count(), before) << "output left behind by: " << args;
}

}  // namespace

TEST(LabelCli, BadInputsFailCleanly) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("elephant.off");
  const std::string q = " -q";
  expect_clean_failure(dir, "label '" + (dir / "missing.off") + "' -k 2" + q, "missing.off");

  test::write_text(dir / "bad.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1\n");
  expect_clean_failure(dir, "label '" + (dir / "bad.off") + "' -k 2" + q, "bad.off");

  test::write_text(dir / "short.txt", "1\n2\n3\n");
  expect_clean_failure(dir, "label '" + mesh + "' -k 2 -a '" + (dir / "short.txt") + "'" + q, "short.txt");

  std::string rows;
  for (int i = 0; i < 2775; ++i) rows += i == 40 ? "nan\n" : "1.5\n";
  test::write_text(dir / "nan.txt", rows);
  expect_clean_failure(dir, "label '" + mesh + "' -k 2 -a '" + (dir / "nan.txt") + "'" + q, "nan.txt:41");

  expect_clean_failure(dir, "label '" + mesh + "' -k 0" + q, "-k");
  test::write_text(dir / "tri.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  expect_clean_failure(dir, "label '" + (dir / "tri.off") + "' -k 4 -a z" + q, "exceeds");
  expect_clean_failure(dir, "label '" + mesh + "' -k 2 --observation bogus" + q, "observation");
  expect_clean_failure(dir, "label '" + mesh + "' -k 2 -a no-such-attribute" + q, "no-such-attribute");
}

TEST(LabelCli, RefusesToOverwriteItsInputAndMissingFolders) {
  test::TempDir dir;
  test::write_text(dir / "tri.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const std::string before = test::read_text(dir / "tri.off");
  test::Run r = run_cli(dir, "label '" + (dir / "tri.off") + "' -k 1 -a z -q --labels '" + (dir / "tri.off") + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(test::read_text(dir / "tri.off"), before);
  r = run_cli(dir, "label '" + (dir / "tri.off") + "' -k 1 -a z -q --out '" + (dir / "nope/o.ply") + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("nope"), std::string::npos) << r.err;
}

TEST(LabelCli, HelpListsEveryOptionWithDefaults) {
  test::TempDir dir;
  const std::string out = dir / "help.txt";
  const int status = std::system((std::string("'") + mrf::test::cli_path() + "' label --help >'" + out + "' 2>&1").c_str());
  ASSERT_EQ(WEXITSTATUS(status), 0);
  const std::string help = test::read_text(out);
  for (const char* opt : {"-k", "--attribute", "--out", "--labels", "--report", "--seed", "--iterations", "--t1",
                          "--cooling", "--beta", "--observation", "--quiet", "--ascii", "--optimizer", "--polish",
                          "--certify", "--filter-passes", "--preset", "--estimation", "--threads", "--sites",
                          "--regions", "--min-region"})
    EXPECT_NE(help.find(opt), std::string::npos) << opt;
  for (const char* def : {"50", "0.97", "nll"}) EXPECT_NE(help.find(def), std::string::npos) << def;
}
