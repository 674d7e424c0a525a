// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmrf graph` and `meshmrf image` end to end.

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <mrf/pgm.hpp>
#include <mrf/random.hpp>
#include <mrf/text_io.hpp>

#include "cli_support.hpp"
#include "test_support.hpp"

using namespace mrf;

TEST(ImageCli, NoisyTwoToneImageIsRecovered) {
  test::TempDir dir;
  const std::size_t w = 96, h = 64;
  GreyImage img{w, h, 255, std::vector<std::uint16_t>(w * h)};
  Labelling truth(w * h);
  test::Normal normal(77);
  for (std::size_t y = 0; y < h; ++y)
    for (std::size_t x = 0; x < w; ++x) {
      // Two tones split by a wavy boundary, grey 100 and 150, noise σ = 40.
      const bool right = static_cast<double>(x) > 48.0 + 10.0 * std::sin(static_cast<double>(y) / 6.0);
      truth[y * w + x] = right;
      const double v = (right ? 150.0 : 100.0) + 40.0 * normal();
      img.pixels[y * w + x] = static_cast<std::uint16_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  write_pgm(dir / "in.pgm", img);
  auto accuracy = [&](const std::string& optimizer) {
    const test::Run r = test::run_cli(dir, "image '" + (dir / "in.pgm") + "' -k 2 -q " + optimizer + " -o '" +
                                               (dir / "out.pgm") + "' --report '" + (dir / "r.json") + "'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const GreyImage out = read_pgm(dir / "out.pgm");
    EXPECT_EQ(out.pixels.size(), w * h);
    std::size_t hit = 0;
    for (std::size_t i = 0; i < out.pixels.size(); ++i) hit += (out.pixels[i] == 255) == (truth[i] == 1);
    return static_cast<double>(hit) / static_cast<double>(w * h);
  };
  std::size_t threshold_hit = 0;
  for (std::size_t i = 0; i < w * h; ++i) threshold_hit += (img.pixels[i] > 125) == (truth[i] == 1);
  const double paper = accuracy("--preset paper"), polished = accuracy("--preset paper --polish"),
               exact = accuracy("--estimation paper"),  // the exact MAP of the paper's model
      defaults = accuracy("");  // exact MAP, em estimation (the default for C = 2)
  std::printf("image: threshold %.4f, paper anneal %.4f, anneal+polish %.4f, exact MAP %.4f, defaults %.4f\n",
              static_cast<double>(threshold_hit) / static_cast<double>(w * h), paper, polished, exact, defaults);
  EXPECT_GE(exact, 0.98);
  EXPECT_GE(defaults, 0.97);
  EXPECT_GT(paper, static_cast<double>(threshold_hit) / static_cast<double>(w * h));
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "r.json"));
  EXPECT_EQ(j["input"]["site_kind"], "pixel");
  EXPECT_GT(j["parameters"]["beta2"].get<double>(), 0.0);
  EXPECT_EQ(j["parameters"]["beta"].get<double>(), 0.0);
}

TEST(GraphCli, RingOfCliquesEndToEndAndErrors) {
  test::TempDir dir;
  // A ring of 400 sites with pair cliques to the next two sites; two arcs.
  const int n = 400;
  std::string cliques, obs;
  Labelling truth(n);
  test::Normal normal(5);
  for (int s = 0; s < n; ++s) {
    cliques += std::to_string(s) + " " + std::to_string((s + 1) % n) + "\n";
    cliques += std::to_string(s) + "," + std::to_string((s + 2) % n) + "\n";
    truth[s] = s < n / 2;
    obs += std::to_string((truth[s] ? 2.0 : 0.0) + normal()) + "\n";
  }
  test::write_text(dir / "c.txt", cliques);
  test::write_text(dir / "o.txt", obs);
  const test::Run r = test::run_cli(dir, "graph --sites 400 --cliques '" + (dir / "c.txt") + "' --observations '" +
                                             (dir / "o.txt") + "' -k 2 -q --labels '" + (dir / "l.txt") +
                                             "' --report '" + (dir / "r.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Eigen::MatrixXd l = read_matrix_file(dir / "l.txt");
  ASSERT_EQ(l.rows(), n);
  std::size_t hit = 0;
  for (int s = 0; s < n; ++s) hit += (l(s, 0) == 1.0) == (truth[s] == 1);
  EXPECT_GT(static_cast<double>(hit) / n, 0.9);
  EXPECT_EQ(nlohmann::json::parse(test::read_text(dir / "r.json"))["input"]["site_kind"], "graph");

  test::write_text(dir / "bad.txt", "0 1\n1 2 400\n");
  const test::Run bad = test::run_cli(dir, "graph --sites 400 --cliques '" + (dir / "bad.txt") + "' --observations '" +
                                               (dir / "o.txt") + "' -k 2 -q --labels '" + (dir / "x.txt") + "'");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("bad.txt:2"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.txt"));
}

// The weight column of a clique file: a ring whose cliques across two points
// weigh 0 splits there even where the observations do not say so, and a bad
// weight is one line naming the file and line.
TEST(GraphCli, WeightedCliquesMoveTheBoundaries) {
  test::TempDir dir;
  const int n = 200;
  std::string plain, weighted, obs;
  test::Normal normal(9);
  for (int s = 0; s < n; ++s) {
    const std::string c = std::to_string(s) + " " + std::to_string((s + 1) % n);
    const bool cut = s == 49 || s == 149;  // cliques (49, 50) and (149, 150)
    plain += c + "\n";
    weighted += c + (cut ? " : 0\n" : " : 4\n");
    // Means 1 on [50, 150), 0 elsewhere, noise 1: an arc's evidence (about
    // 50) is too weak against two boundaries of the unweighted prior of
    // β₂ = 40 (160), enough where the ring is cut for free.
    obs += std::to_string((s >= 50 && s < 150 ? 1.0 : 0.0) + normal()) + "\n";
  }
  test::write_text(dir / "p.txt", plain);
  test::write_text(dir / "w.txt", weighted);
  test::write_text(dir / "o.txt", obs);
  auto run = [&](const std::string& cliques, const std::string& labels) {
    return test::run_cli(dir, "graph --sites 200 --cliques '" + (dir / cliques) + "' --observations '" +
                                  (dir / "o.txt") + "' -k 2 --beta2 40 --optimizer exact -q --labels '" +
                                  (dir / labels) + "'");
  };
  ASSERT_EQ(run("p.txt", "lp.txt").exit_code, 0);
  const test::Run w = run("w.txt", "lw.txt");
  ASSERT_EQ(w.exit_code, 0) << w.err;
  const Eigen::MatrixXd lp = read_matrix_file(dir / "lp.txt"), lw = read_matrix_file(dir / "lw.txt");
  EXPECT_EQ(lp.minCoeff(), lp.maxCoeff());  // one label around the unweighted ring
  for (int s = 0; s < n; ++s) EXPECT_EQ(lw(s, 0) != lw(0, 0), s >= 50 && s < 150) << s;

  test::write_text(dir / "bad.txt", "0 1\n1 2 : -0.5\n");
  const test::Run bad = run("bad.txt", "x.txt");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_CONTAINS(bad.err, "bad.txt:2: weight '-0.5' is not a finite number >= 0");
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.txt"));
}
