// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/clique_file.hpp>
#include <mrf/grid_graph.hpp>
#include <mrf/pgm.hpp>

#include <sys/stat.h>

#include <thread>

#include <gtest/gtest.h>

#include <mrf/clique_weights.hpp>
#include <mrf/error.hpp>
#include <mrf/text_io.hpp>

#include "temp_dir.hpp"

using namespace mrf;

namespace {
void expect_error(const std::function<void()>& f, const std::string& needle) { EXPECT_CONTAINS(test::error_of(f), needle); }
}  // namespace

TEST(CliqueFile, ReadsPairsAndTriplesWithComments) {
  test::TempDir dir;
  test::write_text(dir / "c.txt", "# a graph\n0 1\n1,2,3\n\n 3\t4  # trailing\r\n");
  const SiteGraph g = read_clique_file(dir / "c.txt", 5);
  EXPECT_EQ(g.pairs().size(), 2u);
  EXPECT_EQ(g.triples().size(), 1u);
  EXPECT_EQ(g.degree(3), 3u);
}

TEST(CliqueFile, BadLinesNameTheLine) {
  test::TempDir dir;
  const std::string p = dir / "c.txt";
  test::write_text(p, "0 1\n0 9\n");
  expect_error([&] { read_clique_file(p, 5); }, "c.txt:2: site 9 out of range");
  test::write_text(p, "0 1\n2 2 3\n");
  expect_error([&] { read_clique_file(p, 5); }, "c.txt:2: site 2 repeated");
  test::write_text(p, "0 1 2 3\n");
  expect_error([&] { read_clique_file(p, 5); }, "c.txt:1: 4 indices");
  test::write_text(p, "0\n");
  expect_error([&] { read_clique_file(p, 5); }, "c.txt:1: 1 indices");
  test::write_text(p, "0 -1\n");
  expect_error([&] { read_clique_file(p, 5); }, "c.txt:1: '-1'");
  test::write_text(p, "0 1.5\n");
  expect_error([&] { read_clique_file(p, 5); }, "c.txt:1: '1.5'");
  expect_error([&] { read_clique_file(dir / "none.txt", 5); }, "none.txt");
}

// Every whole-file input reads through mrf::read_file: a folder is one clear
// error (not an empty file), a named pipe is read to its end.
TEST(CliqueFile, FolderIsAnErrorAndANamedPipeIsRead) {
  test::TempDir dir;
  const std::string folder = dir / "sub";
  std::filesystem::create_directory(folder);
  const SiteGraph g = read_clique_data("0 1\n", "g", 2);
  for (const auto& read : std::vector<std::function<void()>>{
           [&] { read_clique_file(folder, 5); },
           [&] { read_pgm(folder); },
           [&] { read_clique_weights(folder, g); },
           [&] { read_file(folder); },
       })
    expect_error(read, folder + ": is a folder, not a file");
  const std::string fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] { test::write_text(fifo, "0 1\n1 2\n"); });
  const SiteGraph piped = read_clique_file(fifo, 3);
  writer.join();
  EXPECT_EQ(piped.pairs().size(), 2u);
}

TEST(CliqueFile, MissingFileNamesTheReason) {
  test::TempDir dir;
  expect_error([&] { read_clique_file(dir / "none.txt", 5); }, "none.txt: cannot open (No such file or directory)");
  expect_error([&] { read_pgm(dir / "none.pgm"); }, "none.pgm: cannot open (No such file or directory)");
}

TEST(CliqueFile, OptionalWeightColumn) {
  test::TempDir dir;
  test::write_text(dir / "c.txt", "0 1 : 2.5\n1,2,3:0  # free\n3 4\n2 4 :1e-1\n");
  const SiteGraph g = read_clique_file(dir / "c.txt", 5);
  ASSERT_TRUE(g.weighted());
  EXPECT_EQ(std::vector<double>(g.pair_weights().begin(), g.pair_weights().end()),
            (std::vector<double>{2.5, 1.0, 0.1}));
  EXPECT_EQ(std::vector<double>(g.triple_weights().begin(), g.triple_weights().end()), std::vector<double>{0.0});
  test::write_text(dir / "ones.txt", "0 1 : 1\n1 2\n");
  EXPECT_FALSE(read_clique_file(dir / "ones.txt", 5).weighted());
}

TEST(CliqueFile, BadWeightsNameTheLine) {
  test::TempDir dir;
  const std::string p = dir / "c.txt";
  for (const auto& [text, needle] : std::vector<std::pair<std::string, std::string>>{
           {"0 1\n1 2 : -1\n", "c.txt:2: weight '-1' is not a finite number >= 0"},
           {"0 1 : nan\n", "c.txt:1: weight 'nan' is not a finite number >= 0"},
           {"0 1 : inf\n", "c.txt:1: weight 'inf' is not a finite number >= 0"},
           {"0 1 : heavy\n", "c.txt:1: weight 'heavy' is not a number"},
           {"0 1 : 2x\n", "c.txt:1: weight '2x' is not a number"},
           {"0 1 :\n", "c.txt:1: no weight after ':'"},
           {"0 1 : 2 3\n", "c.txt:1: '3' after the weight"},
       }) {
    test::write_text(p, text);
    expect_error([&] { read_clique_file(p, 5); }, needle);
  }
}

TEST(Pgm, RoundTripAndAsciiVariant) {
  test::TempDir dir;
  GreyImage img{3, 2, 255, {0, 10, 20, 30, 40, 255}};
  write_pgm(dir / "a.pgm", img);
  const GreyImage back = read_pgm(dir / "a.pgm");
  EXPECT_EQ(back.width, 3u);
  EXPECT_EQ(back.height, 2u);
  EXPECT_EQ(back.pixels, img.pixels);
  test::write_text(dir / "b.pgm", "P2\n# comment\n2 2\n1000\n0 1000\n500 7\n");
  const GreyImage b = read_pgm(dir / "b.pgm");
  EXPECT_EQ(b.maxval, 1000);
  EXPECT_EQ(b.pixels, (std::vector<std::uint16_t>{0, 1000, 500, 7}));
  write_pgm(dir / "c.pgm", b);  // 16-bit samples
  EXPECT_EQ(read_pgm(dir / "c.pgm").pixels, b.pixels);
}

TEST(Pgm, BadFilesAreRefused) {
  test::TempDir dir;
  const std::string p = dir / "x.pgm";
  test::write_text(p, "P6\n2 2\n255\n");
  expect_error([&] { read_pgm(p); }, "not a PGM");
  test::write_text(p, "P5\n4 4\n255\nabc");
  expect_error([&] { read_pgm(p); }, "truncated");
  test::write_text(p, "P2\n2 1\n10\n3 11\n");
  expect_error([&] { read_pgm(p); }, "above maxval");
  test::write_text(p, "P5\n0 4\n255\n");
  expect_error([&] { read_pgm(p); }, "no pixel");
  test::write_text(p, "");
  expect_error([&] { read_pgm(p); }, "x.pgm");
}

TEST(GridGraph, FourNeighbours) {
  const SiteGraph g = grid_site_graph(4, 3);
  EXPECT_EQ(g.pairs().size(), 3u * 3 + 4u * 2);
  EXPECT_EQ(g.degree(0), 2u);
  EXPECT_EQ(g.degree(5), 4u);
  EXPECT_EQ(g.degree(4), 3u);
}
