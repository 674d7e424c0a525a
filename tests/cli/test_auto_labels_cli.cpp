// SPDX-License-Identifier: GPL-3.0-or-later
// `-k auto`, `--k-range`, `--estimation em` and the collapse guard, end to end.

#include <algorithm>
#include <array>
#include <fstream>
#include <numeric>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <mrf/mesh/read_mesh.hpp>
#include <mrf/pgm.hpp>
#include <mrf/text_io.hpp>

#include "cli_support.hpp"
#include "test_support.hpp"

using namespace mrf;
using test::run_cli;

namespace {

// Slabs along the longest bounding-box axis with the given shares of the
// vertices, and an attribute file y = mean[label] + N(0, 1).
struct Planted {
  Labelling truth;
  std::string attribute;
};

Planted planted_slabs(const test::TempDir& dir, const std::string& mesh_path, const std::vector<double>& shares,
                      const std::vector<double>& means, std::uint64_t seed) {
  const mesh::MeshInput in = mesh::read_mesh(mesh_path);
  std::vector<std::array<double, 3>> p;
  for (auto v : in.mesh.vertices()) {
    const auto& q = in.mesh.point(v);
    p.push_back({q.x(), q.y(), q.z()});
  }
  int axis = 0;
  double best = -1.0;
  for (int k = 0; k < 3; ++k) {
    auto [lo, hi] = std::minmax_element(p.begin(), p.end(), [k](const auto& a, const auto& b) { return a[k] < b[k]; });
    if ((*hi)[k] - (*lo)[k] > best) best = (*hi)[k] - (*lo)[k], axis = k;
  }
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a][axis] < p[b][axis]; });
  Planted out{Labelling(p.size()), dir / "planted.txt"};
  double cumulative = 0.0;
  std::size_t start = 0;
  for (std::size_t l = 0; l < shares.size(); ++l) {
    cumulative += shares[l];
    const std::size_t end = l + 1 == shares.size() ? p.size() : static_cast<std::size_t>(cumulative * p.size());
    for (std::size_t i = start; i < end; ++i) out.truth[order[i]] = static_cast<Label>(l);
    start = end;
  }
  const Eigen::MatrixXd y = test::planted_observations(out.truth, means, 1.0, seed);
  std::ofstream f(out.attribute);
  f.precision(17);
  for (Eigen::Index s = 0; s < y.rows(); ++s) f << y(s, 0) << "\n";
  return out;
}

double accuracy_two_labels(const Eigen::MatrixXd& labels, const Labelling& truth) {
  std::size_t same = 0;
  for (std::size_t s = 0; s < truth.size(); ++s) same += labels(static_cast<Eigen::Index>(s), 0) == truth[s];
  const double a = static_cast<double>(same) / static_cast<double>(truth.size());
  return std::max(a, 1.0 - a);
}

void expect_one_line_failure(const test::TempDir& dir, const std::string& args, const std::string& needle) {
  const test::Run r = run_cli(dir, args + " -q --labels '" + (dir / "never.txt") + "'");
  EXPECT_NE(r.exit_code, 0) << args;
  EXPECT_LT(r.exit_code, 128) << args;
  EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\nstderr: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "never.txt")) << args;
}

}  // namespace

TEST(AutoLabelsCli, ChoosesTheTrueCAndReportsEveryScore) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("elephant.off");
  const Planted planted = planted_slabs(dir, mesh, {1.0 / 3, 1.0 / 3, 1.0 / 3}, {0.0, 3.0, 6.0}, 7);
  const test::Run r = run_cli(dir, "label '" + mesh + "' -k auto --k-range 2:5 -a '" + planted.attribute +
                                       "' --labels '" + (dir / "l.txt") + "' --report '" + (dir / "r.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("chose C = 3"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "r.json"));
  EXPECT_EQ(j["labels"], 3);
  EXPECT_EQ(j["parameters"]["alpha"].size(), 3u);
  EXPECT_EQ(j["label_counts"].size(), 3u);
  const nlohmann::json& sel = j["label_selection"];
  ASSERT_TRUE(sel.is_object()) << j.dump();
  EXPECT_EQ(sel["chosen"], 3);
  EXPECT_EQ(sel["criterion"], "pl");
  EXPECT_EQ(sel["range"], nlohmann::json::array({2, 5}));
  ASSERT_EQ(sel["scores"].size(), 4u);
  double best = 1e300;
  int best_c = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const nlohmann::json& s = sel["scores"][i];
    EXPECT_EQ(s["labels"], static_cast<int>(i) + 2);
    for (const char* key : {"labels_used", "score", "log_likelihood", "log_pseudo_likelihood",
                            "log_observation_pseudo_likelihood", "parameters"})
      EXPECT_TRUE(s.contains(key)) << key;
    if (s["score"].get<double>() < best) best = s["score"], best_c = s["labels"];
  }
  EXPECT_EQ(best_c, 3);
  const Eigen::MatrixXd labels = read_matrix_file(dir / "l.txt");
  EXPECT_LE(labels.maxCoeff(), 2.0);

  // --k-criterion names the score; icl finds the same C here and has no
  // observation pseudo-likelihood. At the true C the observations are independent
  // Gaussians given the labels, so pl keeps ρ = 0 and the Gaussians: icl's score.
  const test::Run icl = run_cli(dir, "label '" + mesh + "' -k auto --k-range 2:5 --k-criterion icl -q -a '" +
                                         planted.attribute + "' --report '" + (dir / "i.json") + "'");
  ASSERT_EQ(icl.exit_code, 0) << icl.err;
  const nlohmann::json ji = nlohmann::json::parse(test::read_text(dir / "i.json"))["label_selection"];
  EXPECT_EQ(ji["criterion"], "icl");
  EXPECT_EQ(ji["chosen"], 3);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(ji["scores"][i]["log_observation_pseudo_likelihood"], 0.0);
    EXPECT_EQ(ji["scores"][i]["log_likelihood"], sel["scores"][i]["log_likelihood"]);
  }
  EXPECT_NEAR(ji["scores"][1]["score"].get<double>(), sel["scores"][1]["score"].get<double>(), 1e-6);
  EXPECT_EQ(ji["scores"][1]["parameters"], sel["scores"][1]["parameters"]);

  // A given C has no selection in the report.
  const test::Run fixed = run_cli(dir, "label '" + mesh + "' -k 3 -q -a '" + planted.attribute + "' --report '" +
                                           (dir / "f.json") + "'");
  ASSERT_EQ(fixed.exit_code, 0) << fixed.err;
  EXPECT_TRUE(nlohmann::json::parse(test::read_text(dir / "f.json"))["label_selection"].is_null());
}

TEST(AutoLabelsCli, BadLabelRangesFailWithOneLine) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("elephant.off");
  const std::string base = "label '" + mesh + "' -k auto --k-range ";
  expect_one_line_failure(dir, base + "2-5", "--k-range");
  expect_one_line_failure(dir, base + "a:b", "--k-range");
  expect_one_line_failure(dir, base + "2:", "--k-range");
  expect_one_line_failure(dir, base + "0:3", "at least 1");
  expect_one_line_failure(dir, base + "2:256", "at most 255");
  expect_one_line_failure(dir, base + "5:2", "must not exceed");
  expect_one_line_failure(dir, "label '" + mesh + "' -k 3 --k-range 2:4", "needs -k auto");
  expect_one_line_failure(dir, "label '" + mesh + "' -k 3 --k-criterion icl", "--k-criterion needs -k auto");
  expect_one_line_failure(dir, base + "2:4 --k-criterion aic", "--k-criterion");
  expect_one_line_failure(dir, "label '" + mesh + "' -k bogus", "-k");
  expect_one_line_failure(dir, "label '" + mesh + "' -k 256", "-k");
}

// Two regions of 3 : 1 at Δμ/σ = 1, where the paper's estimation lets
// α outweigh the data. The plain default command must keep both labels.
TEST(AutoLabelsCli, DefaultsKeepBothLabelsOfAnUnbalancedPair) {
  test::TempDir dir;
  for (const char* name : {"elephant.off", "dino.off"}) {
    const std::string mesh = test::sample_mesh(name);
    const Planted planted = planted_slabs(dir, mesh, {0.75, 0.25}, {0.0, 1.0}, 21);
    const test::Run r = run_cli(dir, "label '" + mesh + "' -k 2 -q -a '" + planted.attribute + "' --labels '" +
                                         (dir / "l.txt") + "' --report '" + (dir / "r.json") + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Eigen::MatrixXd labels = read_matrix_file(dir / "l.txt");
    const double ones = labels.sum(), n = static_cast<double>(labels.rows());
    const double acc = accuracy_two_labels(labels, planted.truth);
    std::printf("%s 3:1 at dmu/sigma 1, defaults: label-1 share %.3f, accuracy %.4f\n", name, ones / n, acc);
    EXPECT_GT(std::min(ones, n - ones), 0.15 * n) << name;
    EXPECT_GT(acc, 0.95) << name;
    // The default estimation is spatial: equal α, β by pseudo-likelihood.
    const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "r.json"));
    EXPECT_EQ(j["estimation"]["strategy"], "spatial") << name;
    EXPECT_EQ(j["estimation"]["strategy_requested"], "auto") << name;
    EXPECT_EQ(j["estimation"]["method"], "pseudo-likelihood") << name;
    EXPECT_EQ(j["estimation"]["smoothing_passes"], 2) << name;
    EXPECT_GE(j["estimation"]["beta_scale"].get<double>(), 1.0) << name;  // the island bound's factor
    const auto alpha = j["parameters"]["alpha"].get<std::vector<double>>();
    ASSERT_EQ(alpha.size(), 2u);
    EXPECT_EQ(alpha[0], alpha[1]) << name;
    // --estimation spatial is accepted and gives the same labels as the default.
    const test::Run s = run_cli(dir, "label '" + mesh + "' -k 2 -q --estimation spatial -a '" + planted.attribute +
                                         "' --labels '" + (dir / "s.txt") + "'");
    ASSERT_EQ(s.exit_code, 0) << s.err;
    EXPECT_EQ(test::read_text(dir / "s.txt"), test::read_text(dir / "l.txt")) << name;
  }
}

TEST(AutoLabelsCli, EmEstimationReportsTheMixture) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("dino.off");
  const Planted planted = planted_slabs(dir, mesh, {0.6, 0.4}, {0.0, 2.0}, 5);
  const test::Run r = run_cli(dir, "label '" + mesh + "' -k 2 -q --estimation em -a '" + planted.attribute +
                                       "' --labels '" + (dir / "l.txt") + "' --report '" + (dir / "r.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "r.json"));
  const nlohmann::json& e = j["estimation"];
  EXPECT_EQ(e["strategy"], "em");
  EXPECT_EQ(e["smoothing_passes"], 0);  // the paper's k-means on the raw values
  EXPECT_EQ(e["beta_scale"], 1.0);
  EXPECT_EQ(e["method"], "pseudo-likelihood");
  EXPECT_GT(e["pseudo_likelihood_iterations"].get<int>(), 0);
  ASSERT_TRUE(e["mixture"].is_object());
  EXPECT_GT(e["mixture"]["iterations"].get<int>(), 0);
  const auto w = e["mixture"]["weights"].get<std::vector<double>>();
  ASSERT_EQ(w.size(), 2u);
  // At Δμ/σ = 2 the mixture likelihood is flat (its weights vary by ±0.1 with
  // the noise draw), so only their order and sum are checked here; the engine
  // tests check recovery on larger samples.
  EXPECT_GT(w[0], w[1]);
  EXPECT_NEAR(w[0] + w[1], 1.0, 1e-12);
  for (int l = 0; l < 2; ++l) EXPECT_NEAR(j["parameters"]["alpha"][l].get<double>(), -std::log(w[l]), 1e-9);
  EXPECT_GT(j["parameters"]["beta"].get<double>(), 0.0);
  EXPECT_TRUE(j["seconds"].contains("mixture"));
  EXPECT_GT(accuracy_two_labels(read_matrix_file(dir / "l.txt"), planted.truth), 0.97);

  // ICE reports its re-estimations.
  const test::Run ice = run_cli(dir, "label '" + mesh + "' -k 2 -q --estimation ice -a '" + planted.attribute +
                                         "' --report '" + (dir / "i.json") + "'");
  ASSERT_EQ(ice.exit_code, 0) << ice.err;
  const nlohmann::json ji = nlohmann::json::parse(test::read_text(dir / "i.json"));
  EXPECT_EQ(ji["estimation"]["strategy"], "ice");
  EXPECT_GE(ji["estimation"]["iterations"].get<int>(), 2);
  EXPECT_GE(ji["estimation"]["prior_reestimations"].get<int>(), 1);
  EXPECT_TRUE(ji["estimation"]["mixture"].is_null());
}

TEST(AutoLabelsCli, GraphAndImageChooseC) {
  test::TempDir dir;
  // Image: three grey bands 60 / 130 / 200 with noise σ = 20.
  const std::size_t w = 90, h = 60;
  GreyImage img{w, h, 255, std::vector<std::uint16_t>(w * h)};
  test::Normal normal(3);
  for (std::size_t y = 0; y < h; ++y)
    for (std::size_t x = 0; x < w; ++x)
      img.pixels[y * w + x] = static_cast<std::uint16_t>(
          std::clamp(std::lround(60.0 + 70.0 * static_cast<double>(x * 3 / w) + 20.0 * normal()), 0L, 255L));
  write_pgm(dir / "in.pgm", img);
  test::Run r = run_cli(dir, "image '" + (dir / "in.pgm") + "' -k auto --k-range 1:5 -q -o '" + (dir / "o.pgm") +
                                 "' --report '" + (dir / "ri.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "ri.json"));
  EXPECT_EQ(j["label_selection"]["chosen"], 3);
  EXPECT_EQ(j["label_selection"]["scores"].size(), 5u);
  const GreyImage out = read_pgm(dir / "o.pgm");
  std::vector<std::uint16_t> greys(out.pixels.begin(), out.pixels.end());
  std::sort(greys.begin(), greys.end());
  greys.erase(std::unique(greys.begin(), greys.end()), greys.end());
  EXPECT_EQ(greys, (std::vector<std::uint16_t>{0, 128, 255}));  // grey 255 l / (C − 1) with the chosen C

  // Graph: a 30 by 20 grid given as 2-site cliques, two halves of means 0 and 3.
  // (On a chain-like graph — a ring — the criterion tends to add a label for a
  // run of noise: a line has few boundaries to pay for; docs/algorithm.md.)
  const int gw = 30, gh = 20, n = gw * gh;
  std::string cliques, obs;
  for (int s = 0; s < n; ++s) {
    const int x = s % gw, y = s / gw;
    if (x + 1 < gw) cliques += std::to_string(s) + " " + std::to_string(s + 1) + "\n";
    if (y + 1 < gh) cliques += std::to_string(s) + " " + std::to_string(s + gw) + "\n";
    obs += std::to_string((x < gw / 2 ? 0.0 : 3.0) + normal()) + "\n";
  }
  test::write_text(dir / "c.txt", cliques);
  test::write_text(dir / "obs.txt", obs);
  r = run_cli(dir, "graph --sites 600 --cliques '" + (dir / "c.txt") + "' --observations '" + (dir / "obs.txt") +
                       "' -k auto -q --report '" + (dir / "rg.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(test::read_text(dir / "rg.json"));
  EXPECT_EQ(j["label_selection"]["chosen"], 2);
  EXPECT_EQ(j["label_selection"]["range"], nlohmann::json::array({2, 8}));
  EXPECT_EQ(j["labels"], 2);
}
