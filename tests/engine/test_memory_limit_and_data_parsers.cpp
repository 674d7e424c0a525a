// SPDX-License-Identifier: GPL-3.0-or-later
// mrf/memory_limit.hpp, and the in-memory twins of the file parsers
// (read_matrix_data, read_clique_data, read_pgm_data) that the fuzz targets use.

#include <mrf/clique_file.hpp>
#include <mrf/memory_limit.hpp>
#include <mrf/pgm.hpp>
#include <mrf/text_io.hpp>

#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "temp_dir.hpp"

using namespace mrf;

TEST(MemoryLimit, BudgetIsThePhysicalMemoryOrLess) {
  const std::uint64_t budget = memory_budget();
  EXPECT_GT(budget, std::uint64_t{64} << 20);  // any machine that builds this has more than 64 MB
  EXPECT_EQ(budget, memory_budget());          // computed once
}

TEST(MemoryLimit, RefusesWhatCannotFitAndOverflow) {
  EXPECT_NO_THROW(check_fits_in_memory("small", 1000, 48));
  EXPECT_NO_THROW(check_fits_in_memory("nothing", 0, 48));
  const std::string e = test::error_of([] { check_fits_in_memory("f.off: header declares 1000000000000 vertices",
                                                                 1'000'000'000'000, 48); });
  EXPECT_EQ(e.rfind("f.off: header declares 1000000000000 vertices, at least 48 TB; more than the ", 0), 0u) << e;
  EXPECT_CONTAINS(e, "B of memory");
  EXPECT_EQ(e.find('\n'), std::string::npos);
  // count × size overflows 64 bits: still refused, not wrapped around.
  EXPECT_CONTAINS(test::error_of([] { check_fits_in_memory("x", std::numeric_limits<std::uint64_t>::max() / 2, 16); }),
                  "x, at least");
  // One byte more than the budget is refused, the budget itself is not.
  EXPECT_NO_THROW(check_fits_in_memory("x", memory_budget(), 1));
  EXPECT_CONTAINS(test::error_of([] { check_fits_in_memory("x", memory_budget() + 1, 1); }), "more than");
}

TEST(MemoryLimit, FormatsBytesInDecimalUnits) {
  EXPECT_EQ(format_bytes(512), "512 B");
  EXPECT_EQ(format_bytes(1500), "1.5 kB");
  EXPECT_EQ(format_bytes(48e12), "48 TB");
  EXPECT_EQ(format_bytes(2.5e9), "2.5 GB");
}

TEST(DataParsers, MatrixFromMemoryMatchesTheFile) {
  test::TempDir dir;
  const std::string text = "\xEF\xBB\xBF# c\n1 2\r\n3,4\n";
  const Eigen::MatrixXd from_file = read_matrix_file(dir.write("m.txt", text));
  const Eigen::MatrixXd from_memory = read_matrix_data(text, "m.txt");
  EXPECT_EQ(from_file, from_memory);
  EXPECT_EQ(from_memory.rows(), 2);
  EXPECT_EQ(test::error_of([] { read_matrix_data("1\n2 3\n", "name"); }),
            "name:2: line 2 has 2 columns, expected 1 as on line 1");
  EXPECT_EQ(test::error_of([] { read_matrix_data("1\n2\n", "name", 3, "vertex"); }),
            "name: 2 rows, expected 3 (one per vertex)");
  EXPECT_EQ(test::error_of([] { read_matrix_data("", "name"); }), "name: no data rows (empty file or only comments)");
}

TEST(DataParsers, CliquesFromMemoryMatchTheFileAndHugeSiteCountsFailEarly) {
  test::TempDir dir;
  const std::string text = "0 1\n1,2,3 # c\n";
  const SiteGraph a = read_clique_file(dir.write("c.txt", text), 4);
  const SiteGraph b = read_clique_data(text, "c.txt", 4);
  EXPECT_EQ(a.pairs(), b.pairs());
  EXPECT_EQ(a.triples(), b.triples());
  // A last line without its newline counts too.
  EXPECT_EQ(read_clique_data("0 1\n2 3", "c", 4).pairs().size(), 2u);
  EXPECT_EQ(test::error_of([] { read_clique_data("0 1\n0 4", "c", 4); }), "c:2: site 4 out of range (4 sites)");
  // A site count whose graph cannot fit is refused before anything is built.
  const std::string e = test::error_of([] { read_clique_data("0 1\n", "c.txt", std::size_t{1} << 60); });
  EXPECT_EQ(e.rfind("c.txt: a graph of 1152921504606846976 sites, at least", 0), 0u) << e;
}

TEST(DataParsers, PgmFromMemoryMatchesTheFile) {
  test::TempDir dir;
  const std::string p5 = std::string("P5\n# c\n3 1\n255\n") + char(1) + char(2) + char(200);
  const GreyImage a = read_pgm(dir.write("a.pgm", p5));
  const GreyImage b = read_pgm_data(p5, "a.pgm");
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_EQ(b.pixels, (std::vector<std::uint16_t>{1, 2, 200}));
  EXPECT_EQ(read_pgm_data("P2 2 1 9 4 9", "b").pixels, (std::vector<std::uint16_t>{4, 9}));
  // Truncated data is refused before the pixels are allocated, with the count.
  EXPECT_EQ(test::error_of([] { read_pgm_data("P5 1024 1024 65535\nabcd", "t.pgm"); }),
            "t.pgm: truncated PGM data (2 of 1048576 pixels)");
  EXPECT_EQ(test::error_of([] { read_pgm_data("P2 2 2 9 1 2 3", "t.pgm"); }),
            "t.pgm: truncated or non-numeric PGM data at pixel 3");
  EXPECT_EQ(test::error_of([] { read_pgm_data("P2 2 1 9 1 -2", "t.pgm"); }),
            "t.pgm: truncated or non-numeric PGM data at pixel 1");
  EXPECT_EQ(test::error_of([] { read_pgm_data("P2 1 1 9 99999999999999999999999", "t.pgm"); }),
            "t.pgm: pixel 0 out of range");
  EXPECT_EQ(test::error_of([] { read_pgm_data("P5 1048576 1048576 255\n", "h.pgm"); }),
            "h.pgm: PGM larger than 2^28 pixels");
}
