// SPDX-License-Identifier: GPL-3.0-or-later
// Where outputs go: regular files atomically, symbolic links followed,
// pipes and devices written in place, '-' to standard output (at most one),
// and pictures in the format their extension names.

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <png.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <mrf/pgm.hpp>

#include "cli_support.hpp"
#include "fifo_reader.hpp"

using namespace mrf;
using test::run_cli;
using test::run_cli_capturing_stdout;
namespace fs = std::filesystem;

namespace {

using mrf::test::q;

// A 4 x 4 grid of unit squares, two triangles each, with a bump so that
// `-a z` has several values.
std::string grid_off() {
  std::string s = "OFF\n25 32 0\n";
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 4; ++i) s += std::to_string(i) + " " + std::to_string(j) + " " + (i >= 2 ? "1" : "0") + "\n";
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const int a = j * 5 + i, b = a + 1, c = a + 6, d = a + 5;
      s += "3 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
      s += "3 " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
    }
  return s;
}

// 8 x 2 pixels, left half dark, right half bright.
std::string two_tone_pgm() {
  std::string s = "P2 8 2 255\n";
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 8; ++x) s += std::to_string(x < 4 ? 20 + x : 200 + x) + " ";
  return s + "\n";
}

nlohmann::json without_seconds(nlohmann::json j) {
  j.erase("seconds");
  return j;
}

// Grey levels of a PNG (its red channel), empty if it does not decode.
std::vector<std::uint8_t> png_grey(const std::string& path, int& width, int& height) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str())) return {};
  img.format = PNG_FORMAT_GRAY;
  std::vector<std::uint8_t> grey(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, grey.data(), 0, nullptr)) return {};
  width = int(img.width), height = int(img.height);
  return grey;
}

bool is_png(const std::string& bytes) { return bytes.rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

// Expects exit 1, one line on stderr containing every part, nothing on
// stdout, and the folder as it was.
void expect_refused(const test::TempDir& dir, const std::string& args, const std::vector<std::string>& parts) {
  const std::size_t before = dir.count();
  const test::Run r = run_cli_capturing_stdout(dir, args);
  EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
  for (const std::string& part : parts) EXPECT_CONTAINS(r.err, part);
  EXPECT_EQ(r.out, "") << args;
  EXPECT_EQ(dir.count(), before) << args;
}

}  // namespace

TEST(OutputsCli, DashWritesLabelsReportAndPlyToStandardOutput) {
  test::TempDir dir;
  const std::string mesh = dir.write("m.off", grid_off());
  const std::string label = "label " + q(mesh) + " -k 2 -a z --seed 1 ";
  const test::Run files = run_cli(dir, label + "-q --labels " + q(dir / "l.txt") + " --report " + q(dir / "r.json") +
                                           " -o " + q(dir / "m.ply"));
  ASSERT_EQ(files.exit_code, 0) << files.err;

  // Progress goes to stderr, the data alone to stdout.
  const test::Run labels = run_cli_capturing_stdout(dir, label + "--labels -");
  ASSERT_EQ(labels.exit_code, 0) << labels.err;
  EXPECT_EQ(labels.out, test::read_text(dir / "l.txt"));
  EXPECT_CONTAINS(labels.err, "meshmrf: reading");
  EXPECT_CONTAINS(labels.err, "meshmrf: wrote standard output");

  const test::Run ply = run_cli_capturing_stdout(dir, label + "-o - --labels " + q(dir / "l2.txt"));
  ASSERT_EQ(ply.exit_code, 0) << ply.err;
  EXPECT_EQ(ply.out, test::read_text(dir / "m.ply"));
  EXPECT_EQ(test::read_text(dir / "l2.txt"), test::read_text(dir / "l.txt"));

  const test::Run report = run_cli_capturing_stdout(dir, label + "-q --report -");
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_EQ(without_seconds(nlohmann::json::parse(report.out)),
            without_seconds(nlohmann::json::parse(test::read_text(dir / "r.json"))));
  EXPECT_FALSE(fs::exists(dir / "-"));
  EXPECT_FALSE(fs::exists("-"));
}

TEST(OutputsCli, DashForEveryCommand) {
  test::TempDir dir;
  const std::string mesh = dir.write("m.off", grid_off());
  const std::string pgm = dir.write("i.pgm", two_tone_pgm());
  dir.write("c.txt", "0 1\n1 2\n");
  dir.write("obs.txt", "1\n2\n30\n");
  // Each command once with a file and once with '-': the same bytes.
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"attribute " + q(mesh) + " -q -o ", "a.txt"},
      {"attribute " + q(mesh) + " -q -o " + q(dir / "a2.txt") + " --render ", "a.png"},
      {"graph --sites 3 --cliques " + q(dir / "c.txt") + " --observations " + q(dir / "obs.txt") + " -k 2 -q --labels ",
       "g.txt"},
      {"image " + q(pgm) + " -k 2 -q -o ", "i_out.pgm"},
      {"image " + q(pgm) + " -k 2 -q --labels ", "i.txt"},
      {"render " + q(mesh) + " --scalar " + q(dir / "a.txt") + " --size 40x30 -q -o ", "s.png"},
  };
  for (const auto& [args, name] : runs) {
    const test::Run f = run_cli(dir, args + q(dir / name));
    ASSERT_EQ(f.exit_code, 0) << args << f.err;
    const test::Run d = run_cli_capturing_stdout(dir, args + "-");
    ASSERT_EQ(d.exit_code, 0) << args << d.err;
    EXPECT_EQ(d.out, test::read_text(dir / name)) << args;
    EXPECT_FALSE(d.out.empty()) << args;
  }
  EXPECT_TRUE(is_png(test::read_text(dir / "s.png")));
  EXPECT_EQ(test::read_text(dir / "i_out.pgm").rfind("P5\n", 0), 0u);
  EXPECT_FALSE(fs::exists(dir / "-"));
}

TEST(OutputsCli, AtMostOneOutputIsStandardOutput) {
  test::TempDir dir;
  const std::string mesh = dir.write("m.off", grid_off());
  const std::string pgm = dir.write("i.pgm", two_tone_pgm());
  for (const std::string& args : {"label " + q(mesh) + " -k 2 -a z --labels - --report -",
                                  "label " + q(mesh) + " -k 2 -a z -o - --regions " + q(dir / "r.txt") + " --render -",
                                  "attribute " + q(mesh) + " -o - --render -",
                                  "image " + q(pgm) + " -k 2 -o - --labels -"})
    expect_refused(dir, args, {"meshmrf: error: ", "standard output", "at most one"});
}

TEST(OutputsCli, SymlinkOutputsAreWrittenThrough) {
  test::TempDir dir;
  const std::string mesh = dir.write("m.off", grid_off());
  fs::create_directory(dir.path() / "real");
  const std::string target = dir.write("real/labels.txt", "old\n");
  fs::create_symlink("real/labels.txt", dir / "labels.txt");
  fs::create_symlink("real/new.json", dir / "report.json");  // dangling: its target is created
  const test::Run r = run_cli(dir, "label " + q(mesh) + " -k 2 -a z -q --labels " + q(dir / "labels.txt") +
                                       " --report " + q(dir / "report.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir / "labels.txt"));
  EXPECT_TRUE(fs::is_symlink(dir / "report.json"));
  const std::string written = test::read_text(target);
  EXPECT_EQ(std::count(written.begin(), written.end(), '\n'), 25);
  EXPECT_TRUE(nlohmann::json::parse(test::read_text(dir / "real/new.json")).contains("labels"));
}

// The kernel's links, as /dev/stdout -> /proc/self/fd/1 -> "pipe:[N]": what
// they lead to is written in place, and the link stays.
TEST(OutputsCli, LinkToTheProcessStandardOutputWritesIntoThePipe) {
  test::TempDir dir;
  const std::string mesh = dir.write("m.off", grid_off());
  fs::create_symlink("/proc/self/fd/1", dir / "stdout");
  const test::Run file = run_cli(dir, "label " + q(mesh) + " -k 2 -a z -q --labels " + q(dir / "l.txt"));
  ASSERT_EQ(file.exit_code, 0) << file.err;
  const std::string cmd = q(test::cli_path()) + " label " + q(mesh) + " -k 2 -a z -q --labels " + q(dir / "stdout") +
                          " | cat > " + q(dir / "piped.txt");
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(test::read_text(dir / "piped.txt"), test::read_text(dir / "l.txt"));
  EXPECT_TRUE(fs::is_symlink(dir / "stdout"));
  EXPECT_EQ(dir.count(), 4u);  // m.off, l.txt, stdout, piped.txt
}

TEST(OutputsCli, NamedPipeOutputIsWrittenInPlace) {
  test::TempDir dir;
  const std::string mesh = dir.write("m.off", grid_off());
  const std::string fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const test::Run file = run_cli(dir, "label " + q(mesh) + " -k 2 -a z -q -o " + q(dir / "m.ply"));
  ASSERT_EQ(file.exit_code, 0) << file.err;
  test::FifoReader reader(fifo);
  const test::Run r = run_cli(dir, "label " + q(mesh) + " -k 2 -a z -q -o " + q(fifo));
  const std::string received = reader.finish();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(received, test::read_text(dir / "m.ply"));
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(dir.count(), 3u);  // m.off, m.ply, pipe
}

TEST(OutputsCli, FailedRunRemovesOnlyTheRegularFilesItWrote) {
  if (::geteuid() != 0) GTEST_SKIP() << "mknod of a character device needs root";
  test::TempDir dir;
  const std::string mesh = dir.write("m.off", grid_off());
  const std::string null = dir / "null", full = dir / "full";
  if (::mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0 ||
      ::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0)
    GTEST_SKIP() << "this file system takes no device nodes";
  const std::string target = dir.write("target.ply", "old\n");
  fs::create_symlink("target.ply", dir / "link.ply");
  const std::string fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  test::FifoReader reader(fifo);
  // The report, written last, fails on the full device: the earlier outputs
  // go, except what is not a regular file this run made.
  const test::Run r = run_cli_capturing_stdout(
      dir, "label " + q(mesh) + " -k 2 -a z -q -o " + q(dir / "link.ply") + " --labels " + q(null) + " --regions " +
               q(fifo) + " --render - --report " + q(full));
  const std::string received = reader.finish();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_CONTAINS(r.err, full + ": write failed");
  EXPECT_TRUE(fs::is_symlink(dir / "link.ply"));
  EXPECT_FALSE(fs::exists(target));  // the file this run wrote through the link
  EXPECT_TRUE(fs::is_character_file(null));
  EXPECT_TRUE(fs::is_character_file(full));
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(std::count(received.begin(), received.end(), '\n'), 25);
  EXPECT_TRUE(is_png(r.out));
  EXPECT_EQ(dir.count(), 5u);  // m.off, link.ply, null, full, pipe
}

TEST(OutputsCli, PicturesTakeTheFormatOfTheirExtension) {
  test::TempDir dir;
  const std::string mesh = dir.write("m.off", grid_off());
  const std::string pgm = dir.write("i.pgm", two_tone_pgm());
  const test::Run png = run_cli(dir, "image " + q(pgm) + " -k 2 -q -o " + q(dir / "o.png"));
  ASSERT_EQ(png.exit_code, 0) << png.err;
  int width = 0, height = 0;
  const std::vector<std::uint8_t> grey = png_grey(dir / "o.png", width, height);
  ASSERT_EQ(width, 8);
  ASSERT_EQ(height, 2);
  // The same picture as the PGM: label l drawn as 255 l / (C - 1).
  const test::Run pgm_run = run_cli(dir, "image " + q(pgm) + " -k 2 -q -o " + q(dir / "o.PGM"));
  ASSERT_EQ(pgm_run.exit_code, 0) << pgm_run.err;
  const GreyImage out = read_pgm(dir / "o.PGM");
  ASSERT_EQ(out.pixels.size(), grey.size());
  for (std::size_t i = 0; i < grey.size(); ++i) EXPECT_EQ(grey[i], out.pixels[i]) << i;
  EXPECT_EQ(grey.front(), 0);
  EXPECT_EQ(grey.back(), 255);

  // Any other extension is refused before any work, naming option, path and formats.
  std::string values;
  for (int i = 0; i < 25; ++i) values += std::to_string(i % 7) + "\n";
  dir.write("a.txt", values);
  const std::vector<std::vector<std::string>> refused = {
      {"label " + q(mesh) + " -k 2 -a z --render " + q(dir / "x.ply"), "--render", dir / "x.ply", ".png"},
      {"attribute " + q(mesh) + " --render " + q(dir / "x.jpg"), "--render", dir / "x.jpg", ".png"},
      {"render " + q(mesh) + " --scalar " + q(dir / "a.txt") + " -o " + q(dir / "x.ply"), "-o", dir / "x.ply", ".png"},
      {"render " + q(mesh) + " --scalar " + q(dir / "a.txt") + " -o " + q(dir / "noext"), "-o", dir / "noext", ".png"},
      {"image " + q(pgm) + " -k 2 -o " + q(dir / "x.jpg"), "-o", dir / "x.jpg", ".pgm or .png"},
  };
  for (const auto& c : refused) expect_refused(dir, c[0], {c[1] + " ", c[2], c[3]});
}
