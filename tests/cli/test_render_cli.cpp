// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmrf render`, `label --render` and `attribute --render`.

#include <png.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_support.hpp"

using namespace mrf;

namespace {

// Width and height of a PNG, {0, 0} if it does not decode.
std::pair<int, int> png_size(const std::string& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str())) return {0, 0};
  img.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, rgb.data(), 0, nullptr)) return {0, 0};
  return {int(img.width), int(img.height)};
}

// The RGB pixels of a PNG (empty if it does not decode) and its width.
std::vector<std::uint8_t> png_pixels(const std::string& path, int& width) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  width = 0;
  if (!png_image_begin_read_from_file(&img, path.c_str())) return {};
  img.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, rgb.data(), 0, nullptr)) return {};
  width = int(img.width);
  return rgb;
}

// Fraction of the pixels of rows [row0, row1) that are not white, and the
// number that are black.
std::pair<double, int> coverage(const std::vector<std::uint8_t>& rgb, int width, int row0, int row1) {
  std::size_t n = 0, covered = 0;
  int black = 0;
  for (std::size_t i = std::size_t(row0) * width * 3; i + 2 < rgb.size() && i < std::size_t(row1) * width * 3; i += 3) {
    ++n;
    covered += !(rgb[i] == 255 && rgb[i + 1] == 255 && rgb[i + 2] == 255);
    black += rgb[i] < 16 && rgb[i + 1] < 16 && rgb[i + 2] < 16;
  }
  return {n ? double(covered) / double(n) : 0.0, black};
}

// A box [0, sx] x [0, sy] x [0, sz] as an OFF file, and a file of one value per vertex (its y).
void write_box(const std::string& off, const std::string& values, double sx, double sy, double sz) {
  std::string text = "OFF\n8 12 0\n", v;
  for (int i = 0; i < 8; ++i) {
    text += std::to_string(i & 1 ? sx : 0) + " " + std::to_string(i & 2 ? sy : 0) + " " +
            std::to_string(i & 4 ? sz : 0) + "\n";
    v += std::to_string(i & 2 ? sy : 0) + "\n";
  }
  for (const char* q : {"0 2 3 1", "4 5 7 6", "0 1 5 4", "2 6 7 3", "0 4 6 2", "1 3 7 5"}) {
    int a, b, c, d;
    std::sscanf(q, "%d %d %d %d", &a, &b, &c, &d);
    text += "3 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
    text += "3 " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
  }
  test::write_text(off, text);
  test::write_text(values, v);
}

void expect_one_line_failure(const test::Run& r, const std::string& part) {
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
}

}  // namespace

TEST(RenderCli, LabelledPlyAndLabelRender) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("dino.off");
  const test::Run l = test::run_cli(dir, "label '" + mesh + "' -k 3 -q --out '" + (dir / "dino.ply") + "' --render '" +
                                             (dir / "label.png") + "'");
  ASSERT_EQ(l.exit_code, 0) << l.err;
  EXPECT_EQ(png_size(dir / "label.png"), (std::pair{1024, 768}));

  const test::Run r = test::run_cli(dir, "render '" + (dir / "dino.ply") + "' -q -o '" + (dir / "view.png") +
                                             "' --size 320x240 --view side --flat");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(png_size(dir / "view.png"), (std::pair{320, 240}));
  const test::Run d = test::run_cli(dir, "render '" + (dir / "dino.ply") + "' -q -o '" + (dir / "default.png") + "'");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  EXPECT_EQ(png_size(dir / "default.png"), (std::pair{1024, 768}));

  // Face labels.
  const test::Run f =
      test::run_cli(dir, "label '" + mesh + "' --sites face -k 2 -q --out '" + (dir / "faces.ply") + "'");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const test::Run rf = test::run_cli(dir, "render '" + (dir / "faces.ply") + "' -q --no-edges --view front -o '" +
                                              (dir / "faces.png") + "' --size 64x48");
  ASSERT_EQ(rf.exit_code, 0) << rf.err;
  EXPECT_EQ(png_size(dir / "faces.png"), (std::pair{64, 48}));
}

TEST(RenderCli, ScalarFieldAndAttributeRender) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("dino.off");
  const test::Run a = test::run_cli(dir, "attribute '" + mesh + "' -q -o '" + (dir / "k.txt") + "' --render '" +
                                             (dir / "k.png") + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(png_size(dir / "k.png"), (std::pair{1024, 768}));
  // Any mesh format with --scalar.
  const test::Run r = test::run_cli(dir, "render '" + mesh + "' --scalar '" + (dir / "k.txt") + "' -q -o '" +
                                             (dir / "s.png") + "' --size 200x100 --view top");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(png_size(dir / "s.png"), (std::pair{200, 100}));
}

TEST(RenderCli, BadInputsFailCleanly) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("dino.off");
  const std::string png = dir / "v.png";
  expect_one_line_failure(test::run_cli(dir, "render '" + (dir / "missing.ply") + "' -q -o '" + png + "'"),
                          "missing.ply");
  EXPECT_FALSE(std::filesystem::exists(png));
  for (const std::string size : {"0x10", "10x0", "16385x10", "10", "axb", "10x10x10"}) {
    expect_one_line_failure(test::run_cli(dir, "render '" + mesh + "' -q -o '" + png + "' --size " + size), size);
    EXPECT_FALSE(std::filesystem::exists(png)) << size;
  }
  // A mesh without labels (an OFF, or a PLY without a label property).
  expect_one_line_failure(test::run_cli(dir, "render '" + mesh + "' -q -o '" + png + "'"), "label");
  EXPECT_FALSE(std::filesystem::exists(png));
  const std::string ply = dir / "plain.ply";
  test::write_text(ply,
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "property float quality\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                   "0 0 0 1\n1 0 0 2\n0 1 0 3\n3 0 1 2\n");
  expect_one_line_failure(test::run_cli(dir, "render '" + ply + "' -q -o '" + png + "'"), "plain.ply");
  EXPECT_FALSE(std::filesystem::exists(png));
  // A scalar file with the wrong row count; an unknown view.
  test::write_text(dir / "short.txt", "1\n2\n");
  expect_one_line_failure(
      test::run_cli(dir, "render '" + mesh + "' --scalar '" + (dir / "short.txt") + "' -q -o '" + png + "'"),
      "short.txt");
  EXPECT_FALSE(std::filesystem::exists(png));
  expect_one_line_failure(test::run_cli(dir, "render '" + mesh + "' -q -o '" + png + "' --view back"), "back");
  EXPECT_FALSE(std::filesystem::exists(png));
  // label --render into a missing folder fails before any work, writing nothing.
  const test::Run l = test::run_cli(dir, "label '" + mesh + "' -k 2 -q --labels '" + (dir / "l.txt") +
                                             "' --render '" + (dir / "nope/l.png") + "'");
  expect_one_line_failure(l, "nope/l.png");
  EXPECT_FALSE(std::filesystem::exists(dir / "l.txt"));
}

TEST(RenderCli, LabelAndAttributeRenderSizeViewUp) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("dino.off");
  const test::Run l = test::run_cli(dir, "label '" + mesh + "' -k 2 -q --render '" + (dir / "l.png") +
                                             "' --render-size 64x48 --render-view front --render-up z");
  ASSERT_EQ(l.exit_code, 0) << l.err;
  EXPECT_EQ(png_size(dir / "l.png"), (std::pair{64, 48}));
  const test::Run a = test::run_cli(dir, "attribute '" + mesh + "' -q --render '" + (dir / "a.png") +
                                             "' --render-size 80x60 --render-view side");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(png_size(dir / "a.png"), (std::pair{80, 60}));
  // Without --render they would do nothing: refused before any work.
  expect_one_line_failure(test::run_cli(dir, "label '" + mesh + "' -k 2 -q --labels '" + (dir / "x.txt") +
                                                 "' --render-size 64x48"),
                          "--render");
  EXPECT_FALSE(std::filesystem::exists(dir / "x.txt"));
  expect_one_line_failure(test::run_cli(dir, "attribute '" + mesh + "' -q -o '" + (dir / "y.txt") +
                                                 "' --render-view top"),
                          "--render");
  EXPECT_FALSE(std::filesystem::exists(dir / "y.txt"));
  expect_one_line_failure(test::run_cli(dir, "label '" + mesh + "' -k 2 -q --render '" + (dir / "z.png") +
                                                 "' --render-size 9x"),
                          "--render-size '9x'");
  expect_one_line_failure(test::run_cli(dir, "label '" + mesh + "' -k 2 -q --render '" + (dir / "z.png") +
                                                 "' --render-up w"),
                          "w");
  EXPECT_FALSE(std::filesystem::exists(dir / "z.png"));
}

TEST(RenderCli, BatchModeRendersEachMesh) {
  test::TempDir dir;
  write_box(dir / "a.off", dir / "a.txt", 1, 2, 3);
  write_box(dir / "b.off", dir / "b.txt", 3, 2, 1);
  const test::Run r = test::run_cli(dir, "label '" + (dir / "a.off") + "' '" + (dir / "b.off") + "' -k 2 -q -a '" +
                                             (dir / "a.txt") + "' --output-dir '" + (dir / "out") +
                                             "' --render-each --render-size 40x30");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(png_size(dir / "out/a.png"), (std::pair{40, 30}));
  EXPECT_EQ(png_size(dir / "out/b.png"), (std::pair{40, 30}));
  // --render-each needs batch mode; --render-size in batch mode needs --render-each.
  expect_one_line_failure(test::run_cli(dir, "label '" + (dir / "a.off") + "' -k 2 -q -a '" + (dir / "a.txt") +
                                                 "' --labels '" + (dir / "l.txt") + "' --render-each"),
                          "--render-each");
  expect_one_line_failure(test::run_cli(dir, "label '" + (dir / "a.off") + "' '" + (dir / "b.off") + "' -k 2 -q -a '" +
                                                 (dir / "a.txt") + "' --output-dir '" + (dir / "out2") +
                                                 "' --render-view top"),
                          "--render-each");
  EXPECT_FALSE(std::filesystem::exists(dir / "out2/a.png"));
}

TEST(RenderCli, DefaultViewUpShadingAndLegend) {
  test::TempDir dir;
  // A plate 4 wide (z), 3 high (y), thin along x: face-on by default.
  write_box(dir / "plate.off", dir / "plate.txt", 0.02, 3, 4);
  const auto draw = [&](const std::string& options) {
    const test::Run r = test::run_cli(dir, "render '" + (dir / "plate.off") + "' --scalar '" + (dir / "plate.txt") +
                                               "' -q -o '" + (dir / "p.png") + "' --size 400x300 " + options);
    EXPECT_EQ(r.exit_code, 0) << options << ": " << r.err;
    int width = 0;
    std::vector<std::uint8_t> rgb = png_pixels(dir / "p.png", width);
    EXPECT_EQ(width, 400) << options;
    std::filesystem::remove(dir / "p.png");
    return rgb;
  };
  // Face-on: most of the picture above the legend band; the legend band has digits.
  const std::vector<std::uint8_t> auto_view = draw("");
  EXPECT_GT(coverage(auto_view, 400, 0, 260).first, 0.7);
  EXPECT_GT(coverage(auto_view, 400, 270, 300).second, 20);
  // --no-legend: no black pixel anywhere; iso: at a slant, less covered.
  EXPECT_EQ(coverage(draw("--no-legend"), 400, 0, 300).second, 0);
  EXPECT_LT(coverage(draw("--view iso --no-legend"), 400, 0, 300).first, 0.6);
  // --up x: the plate is 0.02 tall, seen from the side... a thin strip or a face:
  // front (from -z) shows 3 by 0.02, far less than face-on.
  EXPECT_LT(coverage(draw("--up x --view front --no-legend"), 400, 0, 300).first, 0.2);
  // Shading options: flat and smooth differ on a box seen iso.
  EXPECT_NE(draw("--view iso --flat"), draw("--view iso --smooth"));
  EXPECT_EQ(draw("--view iso --flat"), draw("--view iso --crease 0"));
  expect_one_line_failure(test::run_cli(dir, "render '" + (dir / "plate.off") + "' --scalar '" + (dir / "plate.txt") +
                                                 "' -q -o '" + (dir / "p.png") + "' --flat --smooth"),
                          "--smooth");
  expect_one_line_failure(test::run_cli(dir, "render '" + (dir / "plate.off") + "' --scalar '" + (dir / "plate.txt") +
                                                 "' -q -o '" + (dir / "p.png") + "' --crease 200"),
                          "200");
  EXPECT_FALSE(std::filesystem::exists(dir / "p.png"));
}
