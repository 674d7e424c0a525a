// SPDX-License-Identifier: GPL-3.0-or-later
// `label --sites edge|face`, `--regions` and `--min-region` end to end.

#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <mrf/text_io.hpp>

#include "cli_support.hpp"

using namespace mrf;

namespace {
std::map<long, std::size_t> region_sizes(const Eigen::MatrixXd& regions) {
  std::map<long, std::size_t> sizes;
  for (Eigen::Index i = 0; i < regions.rows(); ++i) ++sizes[static_cast<long>(regions(i, 0))];
  return sizes;
}
}  // namespace

TEST(SitesCli, FaceAndEdgeSitesWithRegions) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("elephant.off");  // 2775 vertices, 5558 faces, closed
  for (const auto& [kind, count] : {std::pair<std::string, long>{"face", 5558}, {"edge", 8337}, {"vertex", 2775}}) {
    const test::Run r = test::run_cli(dir, "label '" + mesh + "' -k 2 -q --sites " + kind + " --min-region 30 --out '" +
                                               (dir / (kind + ".ply")) + "' --labels '" + (dir / (kind + ".txt")) +
                                               "' --regions '" + (dir / (kind + "-r.txt")) + "' --report '" +
                                               (dir / (kind + ".json")) + "'");
    ASSERT_EQ(r.exit_code, 0) << kind << ": " << r.err;
    const Eigen::MatrixXd labels = read_matrix_file(dir / (kind + ".txt"));
    const Eigen::MatrixXd regions = read_matrix_file(dir / (kind + "-r.txt"));
    EXPECT_EQ(labels.rows(), count) << kind;
    EXPECT_EQ(regions.rows(), count) << kind;
    const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / (kind + ".json")));
    EXPECT_EQ(j["input"]["site_kind"], kind);
    EXPECT_EQ(j["input"]["sites"], count);
    const auto sizes = region_sizes(regions);
    EXPECT_EQ(j["regions"]["count"].get<std::size_t>(), sizes.size()) << kind;
    EXPECT_GE(j["regions"]["count_before_merge"].get<std::size_t>(), sizes.size()) << kind;
    std::size_t histogram_total = 0;
    for (const auto& bin : j["regions"]["size_histogram"]) histogram_total += bin["count"].get<std::size_t>();
    EXPECT_EQ(histogram_total, sizes.size());
    for (const auto& [id, size] : sizes) EXPECT_GE(size, 30u) << kind << " region " << id;
    // Sites of one region share a label.
    std::map<long, double> region_label;
    for (Eigen::Index i = 0; i < count; ++i) {
      auto [it, fresh] = region_label.emplace(static_cast<long>(regions(i, 0)), labels(i, 0));
      if (!fresh) ASSERT_EQ(it->second, labels(i, 0)) << kind << " site " << i;
    }
  }
}

TEST(SitesCli, RegionsFollowConnectedComponents) {
  test::TempDir dir;
  // Two disjoint tetrahedra: with one label, two regions for every site kind.
  std::string off = "OFF\n8 8 0\n";
  for (int k = 0; k < 2; ++k)
    off += std::to_string(5 * k) + " 0 0\n" + std::to_string(5 * k + 1) + " 0 0\n" + std::to_string(5 * k) +
           " 1 0\n" + std::to_string(5 * k) + " 0 1\n";
  for (int k = 0; k < 2; ++k) {
    const int b = 4 * k;
    auto face = [&](int x, int y, int z) {
      off += "3 " + std::to_string(b + x) + " " + std::to_string(b + y) + " " + std::to_string(b + z) + "\n";
    };
    face(0, 2, 1), face(0, 1, 3), face(0, 3, 2), face(1, 2, 3);
  }
  test::write_text(dir / "two.off", off);
  for (const std::string kind : {"vertex", "face", "edge"}) {
    const test::Run r = test::run_cli(dir, "label '" + (dir / "two.off") + "' -k 1 -a " +
                                               (kind == "vertex" ? "z" : kind == "face" ? "area" : "length") +
                                               " -q --sites " + kind + " --report '" + (dir / "r.json") + "'");
    ASSERT_EQ(r.exit_code, 0) << kind << ": " << r.err;
    EXPECT_EQ(nlohmann::json::parse(test::read_text(dir / "r.json"))["regions"]["count"], 2) << kind;
  }
}
