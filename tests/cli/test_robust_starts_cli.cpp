// SPDX-License-Identifier: GPL-3.0-or-later
// Robust starts end to end: k-means restarts on an image, empty labels and a
// winning start in the report's warnings, inputs the default estimation must
// accept, and the exclusion markers of `-k auto`.

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <mrf/pgm.hpp>

#include "cli_support.hpp"
#include "test_support.hpp"

using namespace mrf;
using test::run_cli;

namespace {

nlohmann::json read_report(const std::string& path) { return nlohmann::json::parse(test::read_text(path)); }

bool has_warning(const nlohmann::json& report, const std::string& needle) {
  for (const auto& w : report["warnings"])
    if (w.get<std::string>().find(needle) != std::string::npos) return true;
  return false;
}

}  // namespace

// A 64 x 48 PGM of four noisy quadrants (grey 20, 50, 80, 230, σ = 15): with
// the defaults, one k-means++ run merged two quadrants and gave a label a
// single pixel; every quadrant now has its label.
TEST(RobustStartsCli, ImageOfFourQuadrantsGetsFourLabels) {
  test::TempDir dir;
  const int w = 64, h = 48;
  GreyImage img{w, h, 255, std::vector<std::uint16_t>(w * h)};
  const double means[4] = {20, 50, 80, 230};
  test::Normal normal(1);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const int q = (r < h / 2 ? 0 : 2) + (c < w / 2 ? 0 : 1);
      img.pixels[r * w + c] = static_cast<std::uint16_t>(std::clamp(std::round(means[q] + 15.0 * normal()), 0.0, 255.0));
    }
  write_pgm(dir / "q.pgm", img);
  const test::Run run =
      run_cli(dir, "image '" + (dir / "q.pgm") + "' -k 4 -q -o '" + (dir / "out.pgm") + "' --report '" + (dir / "r.json") + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = read_report(dir / "r.json");
  ASSERT_EQ(j["label_counts"].size(), 4u);
  for (const auto& count : j["label_counts"]) EXPECT_GT(count.get<int>(), 700) << j["label_counts"].dump();  // 768 each
  // Label l is grey 85 l; labels follow the means, so each quadrant's centre pixel has its own.
  const GreyImage out = read_pgm(dir / "out.pgm");
  EXPECT_EQ(out.pixels[12 * w + 16], 0);
  EXPECT_EQ(out.pixels[12 * w + 48], 85);
  EXPECT_EQ(out.pixels[36 * w + 16], 170);
  EXPECT_EQ(out.pixels[36 * w + 48], 255);
  const nlohmann::json& km = j["estimation"]["kmeans"];
  EXPECT_EQ(km["restarts"], 8);
  EXPECT_GE(km["chosen_restart"].get<int>(), 0);
  EXPECT_LT(km["chosen_restart"].get<int>(), 8);
  EXPECT_GT(km["sum_of_squares"].get<double>(), 0.0);
}

// -k 255 on a 2,775-vertex mesh: the labels the result leaves empty are said.
TEST(RobustStartsCli, EmptyLabelsAreReportedInWarnings) {
  test::TempDir dir;
  const test::Run run =
      run_cli(dir, "label '" + test::sample_mesh("elephant.off") + "' -k 255 -q --report '" + (dir / "r.json") + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = read_report(dir / "r.json");
  const auto& counts = j["label_counts"];
  const auto empty = std::count(counts.begin(), counts.end(), 0);
  ASSERT_GT(empty, 0);
  EXPECT_TRUE(has_warning(j, std::to_string(empty) + " of 255 labels are empty")) << j["warnings"].dump();
}

// The paper's annealing can end above its start: on fandisk it ends above
// the k-means labels (the median filter raises U there). The result is
// never above the optimizer's start or the k-means labels, and the report
// says which start won.
TEST(RobustStartsCli, ResultIsNeverAboveItsStarts) {
  test::TempDir dir;
  const std::string fandisk = test::sample_mesh("fandisk.off"), elephant = test::sample_mesh("elephant.off");
  for (const std::string& args : {"'" + fandisk + "' -k 3 --preset paper",
                                  "'" + elephant + "' -k 3 --preset paper --t1 1000 --cooling 1 --iterations 2"}) {
    const test::Run run = run_cli(dir, "label " + args + " -q --report '" + (dir / "r.json") + "'");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const nlohmann::json j = read_report(dir / "r.json");
    const nlohmann::json& e = j["energy"];
    const double final_energy = e["final"];
    EXPECT_LE(final_energy, e["start"].get<double>()) << args;
    EXPECT_LE(final_energy, e["kmeans"].get<double>()) << args;
    EXPECT_GT(e["trace"].back().get<double>(), final_energy) << args;  // where the annealing ended
    ASSERT_TRUE(e["kept_start"].is_string()) << args << ": " << e.dump();
    EXPECT_DOUBLE_EQ(final_energy, e[e["kept_start"] == "kmeans" ? "kmeans" : "start"].get<double>()) << args;
    EXPECT_TRUE(has_warning(j, "; they are the result")) << j["warnings"].dump();
  }
}

// colored_tetra.ply's `id` (0-3 on the four vertices): one pass of
// neighbour averaging makes the four values equal, and the default
// estimation still takes -k 2, as --estimation paper does.
TEST(RobustStartsCli, DefaultEstimationAcceptsWhatPaperAccepts) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("colored_tetra.ply");
  for (const char* estimation : {"", " --estimation paper", " --estimation spatial"}) {
    const test::Run run = run_cli(dir, "label '" + mesh + "' -k 2 -a ply:id -q" + estimation + " --report '" +
                                           (dir / "r.json") + "'");
    ASSERT_EQ(run.exit_code, 0) << estimation << ": " << run.err;
    const nlohmann::json j = read_report(dir / "r.json");
    EXPECT_EQ(j["label_counts"].size(), 2u);
  }
  EXPECT_TRUE(has_warning(read_report(dir / "r.json"), "k-means ran on the raw observations"));
}

// -k auto --k-range 1:5 on the tetrahedron: the impossible C = 5 is skipped
// with a warning and the rest is labelled and scored; every score says
// whether it was excluded and why.
TEST(RobustStartsCli, AutoLabelsSkipsImpossibleCAndMarksExcludedOnes) {
  test::TempDir dir;
  const test::Run run = run_cli(dir, "label '" + test::sample_mesh("colored_tetra.ply") +
                                         "' -k auto --k-range 1:5 -a ply:id -q --report '" + (dir / "r.json") + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = read_report(dir / "r.json");
  EXPECT_TRUE(has_warning(j, "labels 5 to 5 not tried")) << j["warnings"].dump();
  const nlohmann::json& scores = j["label_selection"]["scores"];
  ASSERT_EQ(scores.size(), 4u) << j["label_selection"].dump();
  for (const auto& s : scores) {
    ASSERT_TRUE(s.contains("excluded")) << s.dump();
    const int C = s["labels"], used = s["labels_used"];
    if (used < C) {
      ASSERT_TRUE(s["excluded"].is_string()) << s.dump();
      const std::string why = s["excluded"];
      EXPECT_EQ(why.rfind(std::to_string(C - used) + " of " + std::to_string(C) + " label", 0), 0u) << why;
      EXPECT_NE(why.find("empty"), std::string::npos) << why;
    } else {
      EXPECT_TRUE(s["excluded"].is_null()) << s.dump();
    }
  }
}
