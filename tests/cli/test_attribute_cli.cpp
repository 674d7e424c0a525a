// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmrf attribute`, geometric specs in `label`, and the roughness
// localisation experiment (noise on one half of a real mesh).

#include <algorithm>
#include <fstream>
#include <iomanip>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <mrf/mesh/mesh_scale.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/random.hpp>
#include <mrf/text_io.hpp>

#include "cli_support.hpp"

using namespace mrf;

namespace {

void write_off(const std::string& path, const mesh::SurfaceMesh& m) {
  std::ofstream f(path);
  f << std::setprecision(17) << "OFF\n" << m.number_of_vertices() << " " << m.number_of_faces() << " 0\n";
  for (auto v : m.vertices()) f << m.point(v).x() << " " << m.point(v).y() << " " << m.point(v).z() << "\n";
  for (auto face : m.faces()) {
    f << m.degree(face);
    for (auto v : m.vertices_around_face(m.halfedge(face))) f << " " << v.idx();
    f << "\n";
  }
}

}  // namespace

TEST(AttributeCli, WritesOneValuePerVertexAndMatchesLabelSpec) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("dino.off");
  const test::Run r = test::run_cli(dir, "attribute '" + mesh + "' --kind curvature --measure max --radius 0.06 -q -o '" +
                                             (dir / "k.txt") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Eigen::MatrixXd k = read_matrix_file(dir / "k.txt");
  ASSERT_EQ(k.rows(), 3916);
  EXPECT_GT(k.maxCoeff(), k.minCoeff());
  // The same field through `label --attribute curvature:max:0.06` and through
  // the file gives the same labels; the report records the settings.
  const test::Run a = test::run_cli(dir, "label '" + mesh + "' -k 2 -q -a curvature:max:0.06 --labels '" +
                                             (dir / "a.txt") + "' --report '" + (dir / "a.json") + "'");
  const test::Run b = test::run_cli(dir, "label '" + mesh + "' -k 2 -q -a '" + (dir / "k.txt") + "' --labels '" +
                                             (dir / "b.txt") + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(test::read_text(dir / "a.txt"), test::read_text(dir / "b.txt"));
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "a.json"));
  EXPECT_EQ(j["attribute"]["settings"]["kind"], "curvature");
  EXPECT_DOUBLE_EQ(j["attribute"]["settings"]["radius_fraction"].get<double>(), 0.06);
  EXPECT_GT(j["attribute"]["settings"]["radius"].get<double>(), 0.0);
  EXPECT_GE(j["seconds"]["attribute"].get<double>(), 0.0);
}

TEST(AttributeCli, BadSpecsFailCleanly) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("elephant.off");
  for (const std::string spec : {"curvature:max:-1", "curvature:bogus", "roughness:max", "curvature:max:abc"}) {
    const test::Run r = test::run_cli(dir, "label '" + mesh + "' -k 2 -q -a " + spec + " --labels '" + (dir / "l.txt") + "'");
    EXPECT_EQ(r.exit_code, 1) << spec;
    EXPECT_NE(r.err.find(spec), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "l.txt"));
  }
  const test::Run r = test::run_cli(dir, "attribute '" + mesh + "' --radius 20 -q -o '" + (dir / "v.txt") + "'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "v.txt"));
}

TEST(AttributeCli, SdfWritesOneValuePerFaceAndIsLabelsField) {
  test::TempDir dir;
  const std::string mesh = test::sample_mesh("elephant.off");
  const test::Run r = test::run_cli(dir, "attribute '" + mesh + "' --kind sdf -q --threads 2 -o '" + (dir / "s.txt") +
                                             "' --render '" + (dir / "s.png") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Eigen::MatrixXd s = read_matrix_file(dir / "s.txt");
  ASSERT_EQ(s.rows(), 5558);  // one per face
  EXPECT_EQ(s.minCoeff(), 0.0);
  EXPECT_EQ(s.maxCoeff(), 1.0);
  EXPECT_TRUE(test::read_text(dir / "s.png").starts_with("\x89PNG"));
  // `label --sites face -a sdf` labels this very field.
  const test::Run a = test::run_cli(dir, "label '" + mesh + "' --sites face -k 3 -q -a sdf --labels '" + (dir / "a.txt") +
                                             "' --report '" + (dir / "a.json") + "'");
  const test::Run b = test::run_cli(dir, "label '" + mesh + "' --sites face -k 3 -q -a '" + (dir / "s.txt") +
                                             "' --labels '" + (dir / "b.txt") + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(test::read_text(dir / "a.txt"), test::read_text(dir / "b.txt"));
  // Fewer rays in a narrower cone give another field; --measure is refused.
  const test::Run c = test::run_cli(dir, "attribute '" + mesh + "' --kind sdf --rays 5 --cone 30 -q -o '" +
                                             (dir / "c.txt") + "'");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(test::read_text(dir / "c.txt"), test::read_text(dir / "s.txt"));
  for (const std::string bad : {" --measure max", " --rays 0", " --cone 200"}) {
    const test::Run e = test::run_cli(dir, "attribute '" + mesh + "' --kind sdf -q -o '" + (dir / "e.txt") + "'" + bad);
    EXPECT_NE(e.exit_code, 0) << bad;
    EXPECT_TRUE(e.err.starts_with("meshmrf: error: ")) << e.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "e.txt")) << bad;
  }
}

// Noise on the vertices of one half of lion-head.off (x above the median),
// then a 2-label MRF run on the roughness map: one label per half.
TEST(AttributeCli, RoughnessLocalisesNoisedHalf) {
  test::TempDir dir;
  mesh::MeshInput in = mesh::read_mesh(test::sample_mesh("lion-head.off"));
  mesh::SurfaceMesh& m = in.mesh;
  std::vector<double> xs;
  for (auto v : m.vertices()) xs.push_back(m.point(v).x());
  std::vector<double> sorted = xs;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  const double amplitude = mesh::mean_edge_length(m);
  SplitMix64 rng(2008);
  std::vector<bool> noised(m.number_of_vertices());
  for (auto v : m.vertices()) {
    noised[v.idx()] = xs[v.idx()] > median;
    double d[3];
    double norm = 0.0;
    do {
      norm = 0.0;
      for (double& c : d) c = 2.0 * rng.uniform() - 1.0, norm += c * c;
    } while (norm > 1.0 || norm < 1e-6);
    const double a = amplitude * (2.0 * rng.uniform() - 1.0) / std::sqrt(norm);
    if (!noised[v.idx()]) continue;
    const auto& p = m.point(v);
    m.point(v) = mesh::Point(p.x() + a * d[0], p.y() + a * d[1], p.z() + a * d[2]);
  }
  write_off(dir / "noised.off", m);
  if (const char* keep = std::getenv("MESHMRF_KEEP")) write_off(std::string(keep), m);
  // The paper's estimation (section 6, as for its Figure 6 roughness labelling), pinned so that
  // the test measures the roughness map, not a change of the default estimation: the
  // Gaussian-mixture EM estimation fits the long upper tail of the rough class with a broad
  // Gaussian and labels more of the clean vertices next to the cut rough (1.000 / 0.918 here).
  const test::Run r = test::run_cli(dir, "label '" + (dir / "noised.off") +
                                             "' -k 2 -q --estimation paper -a roughness::0.05 --labels '" +
                                             (dir / "l.txt") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Eigen::MatrixXd l = read_matrix_file(dir / "l.txt");
  std::size_t noisy_n = 0, noisy_1 = 0, clean_n = 0, clean_0 = 0;
  for (std::size_t i = 0; i < noised.size(); ++i) {
    if (noised[i]) ++noisy_n, noisy_1 += l(static_cast<Eigen::Index>(i), 0) == 1.0;
    else ++clean_n, clean_0 += l(static_cast<Eigen::Index>(i), 0) == 0.0;
  }
  const double noisy_share = static_cast<double>(noisy_1) / noisy_n, clean_share = static_cast<double>(clean_0) / clean_n;
  std::printf("roughness localisation: %.4f of noised vertices in the rough label, %.4f of clean ones in the smooth label\n",
              noisy_share, clean_share);
  // The goal: >= 95 % of the noised vertices in one label and >= 95 % of the
  // clean ones in the other (measured 0.9849 / 0.9864; the misplaced vertices
  // are those adjacent to the other half).
  EXPECT_GE(noisy_share, 0.95);
  EXPECT_GE(clean_share, 0.95);
}
