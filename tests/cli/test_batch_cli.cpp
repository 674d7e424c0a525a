// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmrf label` batch mode: several meshes or a folder, --output-dir, --jobs.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "cli_support.hpp"

namespace {

using mrf::test::read_text;
using mrf::test::run_cli;
using mrf::test::sample_mesh;
using mrf::test::TempDir;

using mrf::test::q;

// Fills a folder with two sample meshes, one broken mesh and a text file.
void fill_input_folder(const TempDir& in) {
  std::filesystem::copy_file(sample_mesh("elephant.off"), in / "elephant.off");
  std::filesystem::copy_file(sample_mesh("dino.off"), in / "dino.off");
  in.write("broken.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n");  // truncated: 2 of 3 vertices, no face
  in.write("notes.txt", "not a mesh\n");
}

TEST(BatchCli, FolderKeepsGoingPastAFailureAndMatchesSingleRuns) {
  const TempDir in;
  fill_input_folder(in);
  const TempDir out;
  const auto batch = run_cli(out, "label " + q(in.path().string()) + " -k 2 --seed 3 --output-dir " +
                                      q(out / "results") + " --jobs 2");
  EXPECT_EQ(batch.exit_code, 1) << batch.err;  // one mesh failed
  EXPECT_NE(batch.err.find("broken.off"), std::string::npos) << batch.err;
  EXPECT_NE(batch.err.find("labelled 2 of 3 meshes"), std::string::npos) << batch.err;
  for (const std::string name : {"elephant", "dino"})
    for (const std::string ext : {".ply", ".labels.txt", ".regions.txt", ".json"})
      EXPECT_TRUE(std::filesystem::exists(out / ("results/" + name + ext))) << name << ext;
  // Nothing of the failing mesh is left behind, and notes.txt was not taken for a mesh.
  for (const auto& e : std::filesystem::directory_iterator(out / "results")) {
    EXPECT_EQ(e.path().filename().string().find("broken"), std::string::npos) << e.path();
    EXPECT_EQ(e.path().filename().string().find("notes"), std::string::npos) << e.path();
  }

  // Each batch result is what a single run with the same options writes.
  const auto single = run_cli(out, "label " + q(in / "dino.off") + " -k 2 --seed 3 --threads 1 --labels " +
                                       q(out / "dino-single.txt") + " -q");
  ASSERT_EQ(single.exit_code, 0) << single.err;
  EXPECT_EQ(read_text(out / "results/dino.labels.txt"), read_text(out / "dino-single.txt"));
}

TEST(BatchCli, SeveralMeshesAllSucceed) {
  const TempDir out;
  const auto r = run_cli(out, "label " + q(sample_mesh("elephant.off")) + " " + q(sample_mesh("dino.off")) +
                                  " -k 2 --output-dir " + q(out / "o"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("labelled 2 of 2 meshes"), std::string::npos) << r.err;
  EXPECT_NE(read_text(out / "o/elephant.json").find("\"labels\""), std::string::npos);
}

TEST(BatchCli, UsageErrors) {
  const TempDir out;
  const std::string two = q(sample_mesh("elephant.off")) + " " + q(sample_mesh("dino.off"));
  // Several meshes without --output-dir.
  auto r = run_cli(out, "label " + two + " -k 2");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--output-dir"), std::string::npos) << r.err;
  // Single-file outputs in batch mode.
  r = run_cli(out, "label " + two + " -k 2 --output-dir " + q(out / "o") + " --labels " + q(out / "x.txt"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("named after each mesh"), std::string::npos) << r.err;
  // Two inputs with the same name would overwrite each other's outputs.
  const TempDir a, b;
  std::filesystem::copy_file(sample_mesh("elephant.off"), a / "m.off");
  std::filesystem::copy_file(sample_mesh("dino.off"), b / "m.off");
  r = run_cli(out, "label " + q(a / "m.off") + " " + q(b / "m.off") + " -k 2 --output-dir " + q(out / "o"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("would both write"), std::string::npos) << r.err;
  // A folder without meshes.
  const TempDir empty;
  empty.write("readme.txt", "x");
  r = run_cli(out, "label " + q(empty.path().string()) + " -k 2 --output-dir " + q(out / "o"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no mesh files"), std::string::npos) << r.err;
  // --jobs 0.
  r = run_cli(out, "label " + two + " -k 2 --output-dir " + q(out / "o") + " --jobs 0");
  EXPECT_GE(r.exit_code, 2) << r.err;  // a usage error (CLI11)
  // None of these wrote anything.
  EXPECT_FALSE(std::filesystem::exists(out / "o"));
}

}  // namespace
