// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmrf segment` end to end on a generated dumbbell whose parts are known.

#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "dumbbell_off.hpp"

using namespace mrf;

namespace {

std::vector<long> read_ids(const std::string& path) {
  std::istringstream in(test::read_text(path));
  std::vector<long> ids;
  for (long v; in >> v;) ids.push_back(v);
  return ids;
}

// The dumbbell with a face of two distinct vertices first: read_mesh skips it.
std::string with_skipped_first_face(const test::Dumbbell& d, std::size_t vertices) {
  std::istringstream in(d.off);
  std::string magic, line, out;
  std::size_t v = 0, f = 0, e = 0;
  in >> magic >> v >> f >> e;
  std::getline(in, line);
  out = "OFF\n" + std::to_string(v) + " " + std::to_string(f + 1) + " 0\n";
  for (std::size_t i = 0; i < vertices && std::getline(in, line); ++i) out += line + "\n";
  out += "3 0 0 1\n";
  while (std::getline(in, line)) out += line + "\n";
  return out;
}

}  // namespace

TEST(SegmentCli, DumbbellGivesItsPartsInEveryOutput) {
  test::TempDir dir;
  const test::Dumbbell d = test::dumbbell_off();
  const std::string mesh = dir.write("dumbbell.off", d.off);
  const test::Run r = test::run_cli(dir, "segment " + test::q(mesh) + " -q --parts 3 -o " + test::q(dir / "d.seg") +
                                             " --out " + test::q(dir / "d.ply") + " --render " +
                                             test::q(dir / "d.png") + " --report " + test::q(dir / "d.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const std::vector<long> ids = read_ids(dir / "d.seg");
  ASSERT_EQ(ids.size(), d.part.size());
  // Each part is one of the known ones, up to a few faces at the creases.
  std::map<std::pair<long, int>, std::size_t> table;
  for (std::size_t f = 0; f < ids.size(); ++f) ++table[{ids[f], d.part[f]}];
  std::size_t agree = 0;
  std::map<long, std::size_t> sizes;
  for (const auto& [key, n] : table) {
    sizes[key.first] += n;
    bool largest = true;
    for (const auto& [other, m] : table)
      if (other.first == key.first && m > n) largest = false;
    if (largest) agree += n;
  }
  EXPECT_EQ(sizes.size(), 3u);
  EXPECT_EQ(sizes.begin()->first, 0);
  EXPECT_EQ(sizes.rbegin()->first, 2);
  EXPECT_GT(static_cast<double>(agree) / static_cast<double>(ids.size()), 0.97);
  EXPECT_EQ(ids.front(), 0);  // numbered by lowest face
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "d.json"));
  EXPECT_EQ(j["segments"]["count"], 3);
  EXPECT_EQ(j["segments"]["parts"], "3");
  EXPECT_EQ(j["segments"]["smooth_boundary"], 0.9);
  ASSERT_EQ(j["segments"]["sizes"].size(), 3u);
  for (const auto& [id, n] : sizes) EXPECT_EQ(j["segments"]["sizes"][static_cast<std::size_t>(id)], n);
  EXPECT_EQ(j["input"]["site_kind"], "face");
  EXPECT_EQ(j["labels"], 5);
  for (const char* key : {"read", "attribute", "label", "merge", "total"}) EXPECT_TRUE(j["seconds"].contains(key)) << key;
  EXPECT_TRUE(test::read_text(dir / "d.ply").starts_with("ply\n"));
  EXPECT_TRUE(test::read_text(dir / "d.png").starts_with("\x89PNG"));
}

TEST(SegmentCli, PartsGivesThatMany) {
  test::TempDir dir;
  const std::string mesh = dir.write("dumbbell.off", test::dumbbell_off().off);
  for (const std::string parts : {"1", "2", "4"}) {
    const test::Run r = test::run_cli(dir, "segment " + test::q(mesh) + " -q --parts " + parts + " -o " +
                                               test::q(dir / "p.seg"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<long> ids = read_ids(dir / "p.seg");
    EXPECT_EQ(std::set<long>(ids.begin(), ids.end()).size(), std::stoul(parts));
    EXPECT_EQ(*std::max_element(ids.begin(), ids.end()), std::stol(parts) - 1);
  }
}

// --weights reaches the labelling: dihedral weights change its energy, and
// the report names the scheme; uniform weights leave no clique_weights entry.
TEST(SegmentCli, WeightsReachTheLabelling) {
  test::TempDir dir;
  const std::string mesh = dir.write("dumbbell.off", test::dumbbell_off().off);
  nlohmann::json report[2];
  const char* schemes[2] = {"uniform", "dihedral"};
  for (int i = 0; i < 2; ++i) {
    const std::string json = dir / (std::string(schemes[i]) + ".json");
    const test::Run r = test::run_cli(dir, "segment " + test::q(mesh) + " -q --weights " + schemes[i] + " -o " +
                                               test::q(dir / "w.seg") + " --report " + test::q(json));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    report[i] = nlohmann::json::parse(test::read_text(json));
  }
  EXPECT_TRUE(report[0]["clique_weights"].is_null());
  EXPECT_EQ(report[1]["clique_weights"]["scheme"], "dihedral");
  // The dumbbell's concave creases make some pairs far cheaper than a flat edge.
  EXPECT_LT(report[1]["clique_weights"]["min"].get<double>(), 0.2 * report[1]["clique_weights"]["max"].get<double>());
  EXPECT_NE(report[0]["energy"]["final"], report[1]["energy"]["final"]);
}

TEST(SegmentCli, SkippedFaceKeepsItsLine) {
  test::TempDir dir;
  const test::Dumbbell d = test::dumbbell_off();
  const std::size_t vertices = 2 + 60 * 32;
  const std::string mesh = dir.write("skipped.off", with_skipped_first_face(d, vertices));
  const test::Run r = test::run_cli(dir, "segment " + test::q(mesh) + " -q -o " + test::q(dir / "s.seg"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  const std::vector<long> ids = read_ids(dir / "s.seg");
  ASSERT_EQ(ids.size(), d.part.size() + 1);
  EXPECT_EQ(ids[0], -1);
  EXPECT_EQ(ids[1], 0);
  for (std::size_t f = 1; f < ids.size(); ++f) EXPECT_GE(ids[f], 0);
}

TEST(SegmentCli, BadInputIsOneLineAndNoOutput) {
  test::TempDir dir;
  const std::string mesh = dir.write("dumbbell.off", test::dumbbell_off(12, 8).off);
  const std::string quad = dir.write("quad.off", "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
                                                 "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n");
  const std::string out = " -q -o " + test::q(dir / "x.seg") + " --report " + test::q(dir / "x.json");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"segment " + test::q(dir / "missing.off") + out, "missing.off"},
      {"segment " + test::q(mesh) + " --parts 0" + out, "--parts"},
      {"segment " + test::q(mesh) + " --parts many" + out, "--parts"},
      {"segment " + test::q(mesh) + " -k 0" + out, "-k"},
      {"segment " + test::q(mesh) + " --min-part 1" + out, "--min-part"},
      {"segment " + test::q(mesh) + " --smooth-boundary 0" + out, "--smooth-boundary"},
      {"segment " + test::q(mesh) + " --smooth-boundary 1.5" + out, "--smooth-boundary"},
      {"segment " + test::q(mesh) + " --out " + test::q(dir / "x.xyz") + out, "x.xyz"},
      {"segment " + test::q(mesh) + " --render " + test::q(dir / "x.jpg") + out, "x.jpg"},
      {"segment " + test::q(mesh) + " --render-size 10x10" + out, "--render"},
      {"segment " + test::q(quad) + out, "triangle"},
      {"segment " + test::q(mesh) + " --weights " + test::q(dir / "no-weights.txt") + out, "no-weights.txt"},
      {"segment " + test::q(mesh) + " --weights " + test::q(dir.write("w.txt", "1\n2\n")) + out, "w.txt"},
      {"segment " + test::q(mesh) + " -q -o " + test::q(mesh), "dumbbell.off"},
  };
  const std::size_t before = dir.count();
  for (const auto& [args, named] : cases) {
    const test::Run r = test::run_cli(dir, args);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_TRUE(r.err.starts_with("meshmrf: error: ")) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(dir.count(), before) << args;
  }
}
