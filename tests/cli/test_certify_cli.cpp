// SPDX-License-Identifier: GPL-3.0-or-later
// `--certify` for any number of labels and `--optimizer trws`, end to end.

#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <mrf/text_io.hpp>

#include "cli_support.hpp"
#include "test_support.hpp"

using namespace mrf;
using test::run_cli;

namespace {

// The certificate keys of a report: a bound at most the final energy and the
// gaps computed from it.
void expect_certificate(const nlohmann::json& j, const std::string& what) {
  const nlohmann::json& e = j["energy"];
  ASSERT_TRUE(e["lower_bound"].is_number()) << what << ": " << e.dump();
  const double final_u = e["final"], bound = e["lower_bound"], sites = j["input"]["sites"];
  EXPECT_LE(bound, final_u) << what;
  EXPECT_NEAR(e["gap"].get<double>(), (final_u - bound) / std::abs(final_u), 1e-12) << what;
  EXPECT_NEAR(e["gap_per_site"].get<double>(), (final_u - bound) / sites, 1e-12) << what;
  EXPECT_TRUE(j["seconds"]["certify"].is_number()) << what;
}

}  // namespace

TEST(CertifyCli, ThreeLabelsGetABound) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("dino.off");
  const std::string report = dir / "r.json", plain_report = dir / "plain.json";
  const test::Run r = run_cli(dir, "label '" + mesh + "' -k 3 --certify --labels '" + (dir / "c.txt") +
                                       "' --report '" + report + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(report));
  expect_certificate(j, "-k 3");
  EXPECT_TRUE(j["energy"]["optimum"].is_null());  // no cut gives the minimum for C = 3
  EXPECT_TRUE(j["energy"]["certify_energy"].is_number());
  EXPECT_NE(r.err.find("lower bound (TRW-S) "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("per site)"), std::string::npos) << r.err;
  // The certificate does not change the labelling.
  const test::Run plain = run_cli(dir, "label '" + mesh + "' -k 3 -q --labels '" + (dir / "p.txt") +
                                           "' --report '" + plain_report + "'");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(read_matrix_file(dir / "c.txt"), read_matrix_file(dir / "p.txt"));
  const nlohmann::json p = nlohmann::json::parse(test::read_text(plain_report));
  EXPECT_TRUE(p["energy"]["lower_bound"].is_null());
  EXPECT_EQ(p["energy"]["final"], j["energy"]["final"]);
}

TEST(CertifyCli, TwoLabelsKeepTheExactMinimumAndAutoCertifiesEveryC) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("elephant.off");
  const test::Run r = run_cli(dir, "label '" + mesh + "' -k 2 -q --certify --report '" + (dir / "r.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "r.json"));
  expect_certificate(j, "-k 2");
  EXPECT_DOUBLE_EQ(j["energy"]["lower_bound"].get<double>(), j["energy"]["optimum"].get<double>());
  EXPECT_TRUE(j["energy"]["certify_energy"].is_null());

  const test::Run a = run_cli(dir, "label '" + mesh + "' -k auto --k-range 2:4 -q --certify --report '" +
                                       (dir / "a.json") + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  expect_certificate(nlohmann::json::parse(test::read_text(dir / "a.json")), "-k auto");
}

TEST(CertifyCli, OptimizerTrwsAndItsOwnBound) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("dino.off");
  const test::Run r = run_cli(dir, "label '" + mesh + "' -k 4 --optimizer trws --certify --report '" +
                                       (dir / "r.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("meshmrf: trws\n"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "r.json"));
  EXPECT_EQ(j["optimizer"], "trws");
  expect_certificate(j, "trws");
  EXPECT_LE(j["energy"]["final"].get<double>(), j["energy"]["start"].get<double>());
  // Its run's bound is the certificate: no second run, so no labelling of its own.
  EXPECT_TRUE(j["energy"]["certify_energy"].is_null());

  // Options of the annealing schedule mean nothing to it.
  const test::Run bad = run_cli(dir, "label '" + mesh + "' -k 3 -q --optimizer trws --iterations 5");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--iterations has no effect with --optimizer trws"), std::string::npos) << bad.err;
}

// `meshmrf graph` shares the options: a ring of pair cliques with C = 3.
TEST(CertifyCli, GraphCommandCertifies) {
  test::TempDir dir;
  const int n = 300;
  std::string cliques, obs;
  test::Normal normal(4);
  for (int s = 0; s < n; ++s) {
    cliques += std::to_string(s) + " " + std::to_string((s + 1) % n) + "\n";
    obs += std::to_string(1.5 * (3 * s / n) + normal()) + "\n";
  }
  test::write_text(dir / "c.txt", cliques);
  test::write_text(dir / "o.txt", obs);
  const test::Run r = run_cli(dir, "graph --sites 300 --cliques '" + (dir / "c.txt") + "' --observations '" +
                                       (dir / "o.txt") + "' -k 3 -q --certify --report '" + (dir / "r.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_certificate(nlohmann::json::parse(test::read_text(dir / "r.json")), "graph");
}

// With --decision mpm the labelling returned is the MPM one: energy.final and
// the gaps are its own, against the same bound, and decision.map_gap is the
// MAP labelling's.
TEST(CertifyCli, DecisionMpmCertifiesTheLabellingReturned) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("dino.off");
  const test::Run r = run_cli(dir, "label '" + mesh + "' -k 3 -q --certify --decision mpm --report '" +
                                       (dir / "r.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "r.json"));
  expect_certificate(j, "mpm");
  const nlohmann::json& d = j["decision"];
  ASSERT_GT(d["changed_sites"].get<int>(), 0);  // else the two labellings and their gaps coincide
  const double map_u = d["map_energy"], bound = j["energy"]["lower_bound"];
  EXPECT_NE(j["energy"]["final"].get<double>(), map_u);
  EXPECT_LE(bound, map_u);
  EXPECT_NEAR(d["map_gap"].get<double>(), (map_u - bound) / std::abs(map_u), 1e-12);
  // Without --certify there is no gap of either labelling.
  const test::Run plain = run_cli(dir, "label '" + mesh + "' -k 3 -q --decision mpm --report '" + (dir / "p.json") + "'");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_TRUE(nlohmann::json::parse(test::read_text(dir / "p.json"))["decision"]["map_gap"].is_null());
}
