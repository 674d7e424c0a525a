// SPDX-License-Identifier: GPL-3.0-or-later
// What the command line says back: unknown words named, numbers refused with
// their range, options without effect refused or warned about, warnings shown
// once even with -q, progress named after what runs, one attribute-spec parser
// for `attribute` and `label -a`, and report fields as docs/cli.md defines them.

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace {

using mrf::test::read_text;
using mrf::test::run_cli;
using mrf::test::sample_mesh;
using mrf::test::TempDir;

using mrf::test::q;

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + needle.size())) ++n;
  return n;
}

// `meshmrf ARGS` with its standard output (run_cli discards it).
std::string stdout_of(const TempDir& dir, const std::string& args) {
  const std::string out = dir / ".stdout";
  const std::string cmd = q(mrf::test::cli_path()) + " " + args + " >" + q(out) + " 2>/dev/null";
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << args;
  return read_text(out);
}

// A w × h grid of unit squares split in triangles, heights varying so that
// every attribute is defined; `extra` faces are appended as given.
std::string grid_off(int w, int h, const std::vector<std::vector<int>>& extra = {}) {
  std::string v, f;
  for (int j = 0; j <= h; ++j)
    for (int i = 0; i <= w; ++i)
      v += std::to_string(i) + " " + std::to_string(j) + " " + std::to_string(0.1 * ((i * 7 + j * 3) % 5)) + "\n";
  int faces = 0;
  const auto id = [&](int i, int j) { return std::to_string(j * (w + 1) + i); };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      f += "3 " + id(i, j) + " " + id(i + 1, j) + " " + id(i + 1, j + 1) + "\n";
      f += "3 " + id(i, j) + " " + id(i + 1, j + 1) + " " + id(i, j + 1) + "\n";
      faces += 2;
    }
  for (const auto& face : extra) {
    f += std::to_string(face.size());
    for (int x : face) f += " " + std::to_string(x);
    f += "\n";
    ++faces;
  }
  return "OFF\n" + std::to_string((w + 1) * (h + 1)) + " " + std::to_string(faces) + " 0\n" + v + f;
}

nlohmann::json report(const std::string& path) { return nlohmann::json::parse(read_text(path)); }

TEST(QuietCli, WarningsAreShownOnceWithAndWithoutQuiet) {
  const TempDir dir;
  const std::string mesh = dir.write("m.off", grid_off(4, 4, {{0, 0, 1}}));  // one degenerate face
  for (const std::string quiet : {"", " -q"}) {
    // beta < 0: minimum cuts cannot represent the model, auto falls back to annealing.
    const auto r = run_cli(dir, "label " + q(mesh) + " -k 2 -a x --beta -0.5 --seed 1" + quiet);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(count(r.err, "warning: skipped 1 face"), 1u) << quiet << "\n" << r.err;
    EXPECT_EQ(count(r.err, "minimum cuts cannot represent the model"), 1u) << quiet << "\n" << r.err;
    const auto a = run_cli(dir, "attribute " + q(mesh) + " -o " + q(dir / "v.txt") + quiet);
    ASSERT_EQ(a.exit_code, 0) << a.err;
    EXPECT_EQ(count(a.err, "warning: skipped 1 face"), 1u) << quiet << "\n" << a.err;
  }
  // -q silences the progress: warnings are all that is left.
  const auto r = run_cli(dir, "label " + q(mesh) + " -k 2 -a x -q");
  EXPECT_EQ(count(r.err, "\n"), count(r.err, "meshmrf: warning: ")) << r.err;
  EXPECT_EQ(count(r.err, "warning: skipped 1 face"), 1u) << r.err;
}

TEST(UsageCli, UnknownCommandsAndOptionsAreNamed) {
  const TempDir dir;
  auto r = run_cli(dir, "lable x.off -k 2");
  EXPECT_GE(r.exit_code, 1);
  EXPECT_NE(r.err.find("lable"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("label"), std::string::npos) << r.err;  // the commands there are
  r = run_cli(dir, "--bogus");
  EXPECT_GE(r.exit_code, 1);
  EXPECT_NE(r.err.find("--bogus"), std::string::npos) << r.err;
  r = run_cli(dir, "label x.off -k 2 --bogus");
  EXPECT_GE(r.exit_code, 1);
  EXPECT_NE(r.err.find("--bogus"), std::string::npos) << r.err;
  // `meshmrf help` is the help, as --help.
  r = run_cli(dir, "help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(stdout_of(dir, "help").find("label"), std::string::npos);
  EXPECT_EQ(stdout_of(dir, "help label"), stdout_of(dir, "label --help"));
}

TEST(UsageCli, NumbersOutOfRangeAreRefusedWithTheirRange) {
  const TempDir dir;
  const std::string mesh = dir.write("m.off", grid_off(4, 4));
  const std::string pgm = dir.write("i.pgm", "P2\n2 2\n255\n0 10 200 250\n");
  const std::string cliques = dir.write("c.txt", "0 1\n1 2\n");
  const std::string obs = dir.write("o.txt", "0\n1\n5\n");
  const std::string label = "label " + q(mesh) + " -k 2 -a x --labels " + q(dir / "l.txt") + " ";
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {label + "--seed -1", "--seed: -1 is not an integer from 0 to 18446744073709551615"},
      {label + "--seed 18446744073709551616", "--seed: 18446744073709551616 is not an integer from 0 to 18446744073709551615"},
      {label + "--seed 1.5", "--seed: 1.5 is not an integer from 0 to"},
      {label + "--min-region -1", "--min-region: -1 is not an integer from 0 to"},
      {label + "--iterations -1", "--iterations: -1 is not an integer from 0 to 1000000"},
      {label + "--filter-passes -2", "--filter-passes: -2 is not an integer from 0 to 1000"},
      {label + "--threads -1", "--threads: -1 is not an integer from 0 to 1024"},
      {label + "--t1 -1", "--t1: -1 is not a number > 0"},
      {label + "--t1 0", "--t1: 0 is not a number > 0"},
      {label + "--cooling 0", "--cooling: 0 is not a number > 0 and <= 1"},
      {label + "--cooling 1.5", "--cooling: 1.5 is not a number > 0 and <= 1"},
      {label + "--beta nan", "--beta: nan is not a finite number"},
      {"label " + q(mesh) + " " + q(mesh) + " -k 2 --output-dir " + q(dir / "out") + " --jobs 0",
       "--jobs: 0 is not an integer from 1 to 1024"},
      {"graph --sites -1 --cliques " + q(cliques) + " --observations " + q(obs) + " -k 2",
       "--sites: -1 is not an integer from 1 to"},
      {"graph --sites 3 --cliques " + q(cliques) + " --observations " + q(obs) + " -k 2 --seed -3",
       "--seed: -3 is not an integer from 0 to"},
      {"image " + q(pgm) + " -k 2 --seed -1", "--seed: -1 is not an integer from 0 to"},
      {"attribute " + q(mesh) + " --radius -0.1", "radius -0.1 must be"},
      {"attribute " + q(mesh) + " --threads -1", "--threads: -1 is not an integer from 0 to 1024"},
      {"render " + q(mesh) + " -o " + q(dir / "p.png") + " --size 0x3", "each 1..16384"},
  };
  for (const Case& c : cases) {
    const auto r = run_cli(dir, c.args);
    EXPECT_GE(r.exit_code, 1) << c.args;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\nstderr: " << r.err;
    EXPECT_EQ(count(r.err, "\n"), 1u) << c.args << "\nstderr: " << r.err;
    EXPECT_EQ(r.err.find("0000000"), std::string::npos) << c.args << "\nstderr: " << r.err;  // shortest numbers
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "l.txt"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  // The largest seed is a seed.
  const auto r = run_cli(dir, label + "--seed 18446744073709551615 -q");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(UsageCli, OptionsWithoutEffectAreRefusedOrWarned) {
  const TempDir dir;
  const std::string mesh = dir.write("m.off", grid_off(6, 6));
  const std::string pgm = dir.write("i.pgm", "P2\n3 2\n255\n0 10 200 250 20 230\n");
  const std::string label = "label " + q(mesh) + " --labels " + q(dir / "l.txt") + " -a ";
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> errors = {
      {label + "x -k 2 --jobs 2", "--jobs needs --output-dir"},
      {label + "x -k 3 --optimizer expansion --polish", "--polish has no effect with --optimizer expansion"},
      {label + "x -k 2 --optimizer exact --polish", "--polish has no effect with --optimizer exact"},
      {label + "x -k 2 --optimizer icm --polish", "--polish has no effect with --optimizer icm"},
      {label + "x -k 2 --optimizer exact --iterations 10", "--iterations has no effect with --optimizer exact"},
      {label + "x -k 3 --optimizer expansion --t1 2", "--t1 has no effect with --optimizer expansion"},
      {label + "x -k 3 --optimizer icm --cooling 0.9", "--cooling has no effect with --optimizer icm"},
      {label + "x -k 2 --beta2 1", "--beta2 has no effect: the site graph has no 2-site cliques"},
      {label + "area -k 2 --sites face --beta 1", "--beta has no effect: the site graph has no 3-site cliques"},
      {"image " + q(pgm) + " -k 2 --beta 1", "--beta has no effect: the site graph has no 3-site cliques"},
  };
  for (const Case& c : errors) {
    const auto r = run_cli(dir, c.args + " -q");
    EXPECT_EQ(r.exit_code, 1) << c.args << "\nstderr: " << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\nstderr: " << r.err;
    EXPECT_EQ(count(r.err, "\n"), 1u) << c.args << "\nstderr: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "l.txt")) << c.args;
  }
  // Where the optimizer is chosen by auto the schedule options and --polish may
  // apply (annealing when beta < 0): a warning when the run used none of them.
  const auto w = run_cli(dir, label + "x -k 3 --polish --iterations 10 -q --report " + q(dir / "r.json"));
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_NE(w.err.find("warning: --polish had no effect: the optimizer auto ran expansion"), std::string::npos)
      << w.err;
  EXPECT_NE(w.err.find("warning: --iterations had no effect: the optimizer auto ran expansion"), std::string::npos)
      << w.err;
  const nlohmann::json j = report(dir / "r.json");
  EXPECT_NE(j["warnings"].dump().find("--polish had no effect"), std::string::npos) << j["warnings"];
  // The same options where they apply are taken without a word.
  for (const std::string ok : {"x -k 3 --optimizer anneal --polish --iterations 5 --t1 2 --cooling 0.9",
                               "area -k 2 --sites face --beta2 1", "x -k 2 --beta 1"}) {
    const auto r = run_cli(dir, label + ok + " -q");
    EXPECT_EQ(r.exit_code, 0) << ok << "\n" << r.err;
    EXPECT_EQ(r.err.find("effect"), std::string::npos) << ok << "\n" << r.err;
  }
}

TEST(MessagesCli, SummaryNamesTheBetaOfTheCliquesPresent) {
  const TempDir dir;
  const std::string mesh = dir.write("m.off", grid_off(6, 6));
  auto r = run_cli(dir, "label " + q(mesh) + " -k 2 -a area --sites face --beta2 1.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(" beta2 1.5,"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(" beta "), std::string::npos) << r.err;
  r = run_cli(dir, "label " + q(mesh) + " -k 2 -a x --beta 0.75");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(" beta 0.75,"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("beta2"), std::string::npos) << r.err;
}

TEST(MessagesCli, StagesAreNamedAfterWhatRuns) {
  const TempDir dir;
  const std::string mesh = sample_mesh("fandisk.off");
  auto r = run_cli(dir, "label " + q(mesh) + " -k 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("meshmrf: exact\n"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("anneal"), std::string::npos) << r.err;
  r = run_cli(dir, "label " + q(mesh) + " -k 4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("meshmrf: expansion\n"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("meshmrf: expansion cycle 1/"), std::string::npos) << r.err;  // every cycle
  EXPECT_EQ(r.err.find("anneal"), std::string::npos) << r.err;
  r = run_cli(dir, "label " + q(mesh) + " -k 3 --optimizer anneal --iterations 10");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("meshmrf: anneal\n"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("meshmrf: anneal sweep 10/10"), std::string::npos) << r.err;
  // The attribute stages name their estimator.
  r = run_cli(dir, "attribute " + q(mesh) + " --kind roughness");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("meshmrf: roughness: Taubin smoothing"), std::string::npos) << r.err;
  r = run_cli(dir, "label " + q(mesh) + " -k 2 --sites face -a sdf");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("meshmrf: shape diameter function"), std::string::npos) << r.err;
  r = run_cli(dir, "label " + q(mesh) + " -k 2 -a curvature:max:0.02");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("meshmrf: normal-cycle curvature"), std::string::npos) << r.err;
}

TEST(MessagesCli, SmallRadiusWarningsPrintTwiceTheMeanEdgeLength) {
  const TempDir dir;
  const std::string mesh = sample_mesh("fandisk.off");
  for (const std::string spec : {"curvature-jet:max:0.001", "curvature:max:0.001", "roughness::0.001"}) {
    const auto r = run_cli(dir, "label " + q(mesh) + " -k 2 -a " + spec + " --report " + q(dir / "r.json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const double edge = report(dir / "r.json")["attribute"]["settings"]["mean_edge_length"];
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.err, m, std::regex("below 2 mean edge lengths \\(([0-9.e+-]+)"))) << r.err;
    EXPECT_NEAR(std::stod(m[1]), 2 * edge, 1e-3 * edge) << spec << "\n" << r.err;
  }
}

TEST(MessagesCli, HelpNamesEachCommandsSites) {
  const TempDir dir;
  const std::string label = stdout_of(dir, "label --help");
  EXPECT_EQ(label.find("vertexs"), std::string::npos);
  EXPECT_EQ(label.find("in vertex order"), std::string::npos);
  EXPECT_NE(label.find("per --sites"), std::string::npos);
  EXPECT_NE(stdout_of(dir, "image --help").find("number of pixels"), std::string::npos);
  EXPECT_NE(stdout_of(dir, "graph --help").find("number of sites"), std::string::npos);
}

TEST(MessagesCli, BatchErrorsNameTheMesh) {
  const TempDir dir;
  const std::string good = dir.write("good.off", grid_off(4, 4));
  const std::string tiny = dir.write("tiny.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const auto r = run_cli(dir, "label " + q(good) + " " + q(tiny) + " -k 4 -a x --output-dir " + q(dir / "out"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, std::regex("meshmrf: error: [^\n]*"))) << r.err;
  EXPECT_NE(m.str().find(tiny + ": "), std::string::npos) << r.err;
  EXPECT_NE(m.str().find("exceeds the 3 sites"), std::string::npos) << r.err;
}

TEST(AttributeSpecCli, AttributeAndLabelAcceptTheSameSpecs) {
  const TempDir dir;
  const std::string mesh = dir.write("m.off", grid_off(6, 6));
  // Roughness has no measure: refused by both, with the same words.
  const auto a = run_cli(dir, "attribute " + q(mesh) + " --kind roughness --measure min -o " + q(dir / "v.txt"));
  const auto l = run_cli(dir, "label " + q(mesh) + " -k 2 -a roughness:min");
  for (const auto& r : {a, l}) {
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("roughness takes no measure, got \"min\""), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "v.txt"));
  // Radius 0 is the ring neighbourhood in both.
  for (const std::string spec : {"curvature:max", "curvature:max:0", "roughness::0", "curvature-jet:mean:0"}) {
    const auto r = run_cli(dir, "label " + q(mesh) + " -k 2 -q -a " + spec + " --labels " + q(dir / "l.txt"));
    EXPECT_EQ(r.exit_code, 0) << spec << "\n" << r.err;
  }
  ASSERT_EQ(run_cli(dir, "attribute " + q(mesh) + " --radius 0 -q -o " + q(dir / "a0.txt")).exit_code, 0);
  ASSERT_EQ(run_cli(dir, "attribute " + q(mesh) + " -q -o " + q(dir / "a.txt")).exit_code, 0);
  EXPECT_EQ(read_text(dir / "a0.txt"), read_text(dir / "a.txt"));
  ASSERT_EQ(run_cli(dir, "label " + q(mesh) + " -k 2 -q -a curvature:max:0 --labels " + q(dir / "l0.txt")).exit_code, 0);
  ASSERT_EQ(run_cli(dir, "label " + q(mesh) + " -k 2 -q -a " + q(dir / "a.txt") + " --labels " + q(dir / "la.txt")).exit_code, 0);
  EXPECT_EQ(read_text(dir / "l0.txt"), read_text(dir / "la.txt"));
  // The missing-file error lists every built-in, the geometric kinds too.
  const auto r = run_cli(dir, "label " + q(mesh) + " -k 2 -a nosuch");
  EXPECT_EQ(r.exit_code, 1);
  for (const std::string name : {"curvature[", "curvature-jet", "roughness", "mean-curvature", "xyz", "ply:NAME"})
    EXPECT_NE(r.err.find(name), std::string::npos) << name << "\n" << r.err;
}

TEST(ReportCli, RenderTimeThreadsAndSettingsAsDocumented) {
  const TempDir dir;
  const std::string mesh = sample_mesh("fandisk.off");
  auto r = run_cli(dir, "label " + q(mesh) + " -k 2 -q -a curvature:max --render " + q(dir / "p.png") +
                            " --labels " + q(dir / "l.txt") + " --report " + q(dir / "r.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = report(dir / "r.json");
  ASSERT_TRUE(j["seconds"].contains("render")) << j["seconds"];
  EXPECT_GT(j["seconds"]["render"].get<double>(), 0.0);
  // threads 0 = all cores, reported as the count used.
  const int used = j["anneal"]["threads"];
  EXPECT_GE(used, 1);
  EXPECT_EQ(used, j["attribute"]["settings"]["threads"].get<int>());
  r = run_cli(dir, "label " + q(mesh) + " -k 2 -q --threads 2 -a curvature:max --report " + q(dir / "r2.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = report(dir / "r2.json");
  EXPECT_EQ(j["anneal"]["threads"], 2);
  EXPECT_EQ(j["attribute"]["settings"]["threads"], 2);
  // Face and edge sites keep the settings of a geometric vertex attribute.
  for (const std::string sites : {"face", "edge"}) {
    r = run_cli(dir, "label " + q(mesh) + " -k 2 -q --sites " + sites + " -a vertex:curvature:max:0.02 --report " +
                         q(dir / "f.json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    j = report(dir / "f.json");
    ASSERT_TRUE(j["attribute"]["settings"].is_object()) << sites << ": " << j["attribute"];
    EXPECT_EQ(j["attribute"]["settings"]["kind"], "curvature");
    EXPECT_DOUBLE_EQ(j["attribute"]["settings"]["radius_fraction"].get<double>(), 0.02);
  }
}

}  // namespace
