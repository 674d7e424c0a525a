// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "curvature_test_util.hpp"
#include "mrf/error.hpp"
#include "mrf/mesh/generate.hpp"
#include "mrf/mesh/mesh_scale.hpp"
#include "mrf/mesh/roughness.hpp"
#include "mrf/mesh/taubin_smoothing.hpp"

using namespace mrf::mesh;

TEST(Taubin, KeepsSphereAndRemovesNoise) {
  const SurfaceMesh clean = icosphere(4, 1.0);
  const SurfaceMesh smooth = taubin_smooth(clean);
  double drift = 0.0;
  for (auto v : smooth.vertices()) drift = std::max(drift, std::abs(test::point_of(smooth, v.idx()).norm() - 1.0));
  EXPECT_LT(drift, 0.01);  // no shrinkage to speak of
  const double e = mean_edge_length(clean);
  const SurfaceMesh noisy = test::add_noise(clean, 0.3 * e, 7, [](std::size_t) { return true; });
  const SurfaceMesh denoised = taubin_smooth(noisy);
  auto rms = [](const SurfaceMesh& m) {
    double s = 0;
    for (auto v : m.vertices()) s += std::pow(test::point_of(m, v.idx()).norm() - 1.0, 2);
    return std::sqrt(s / m.number_of_vertices());
  };
  EXPECT_LT(rms(denoised), 0.5 * rms(noisy));
  EXPECT_THROW(taubin_smooth(clean, {.iterations = 1, .lambda = 0.5, .mu = -0.4}), mrf::Error);
}

TEST(Roughness, NearZeroOnCleanSphereAndMonotoneInNoise) {
  const SurfaceMesh clean = icosphere(5, 1.0);
  const double e = mean_edge_length(clean);
  std::vector<double> means;
  for (const double a : {0.0, 0.05, 0.1, 0.2, 0.4}) {
    const SurfaceMesh m = a == 0.0 ? clean : test::add_noise(clean, a * e, 42, [](std::size_t) { return true; });
    const RoughnessResult r = roughness(m, {.window = 0.02});
    means.push_back(r.roughness.mean());
    EXPECT_GE(r.roughness.minCoeff(), 0.0);
    std::cout << "[roughness icosphere(5), noise " << a << " edge] mean = " << means.back()
              << ", max = " << r.roughness.maxCoeff() << "\n";
  }
  // R is a normal displacement in mean edge lengths: on the clean sphere only
  // the slight shrinkage of one λ|μ step moves the vertices, by about 0.1 % of an edge.
  EXPECT_LT(means[0], 0.002);
  for (std::size_t i = 1; i < means.size(); ++i) EXPECT_GT(means[i], means[i - 1] * 1.2) << i;
  EXPECT_GT(means[1], 5 * means[0]);
}

// Noise along the normal of amplitude a mean edge lengths gives R proportional to a
// (within 15 % from 0.1 to 1 edge; a little less at 1, where one smoothing step leaves
// part of the noise in S): the measure reads the noise in the unit it is given in.
TEST(Roughness, ProportionalToNormalNoise) {
  const SurfaceMesh clean = icosphere(5, 1.0);
  const double e = mean_edge_length(clean);
  std::vector<double> per_edge;
  for (const double a : {0.1, 0.3, 1.0}) {
    SurfaceMesh m = clean;
    std::mt19937_64 rng(11);
    for (auto v : m.vertices()) {
      const Eigen::Vector3d p = test::point_of(clean, v.idx());
      const Eigen::Vector3d q = p + a * e * test::uniform_pm1(rng) * p.normalized();
      m.point(v) = Point(q.x(), q.y(), q.z());
    }
    per_edge.push_back(roughness(m).roughness.mean() / a);
    std::cout << "[roughness icosphere(5), normal noise " << a << " edge] mean R / a = " << per_edge.back() << "\n";
  }
  for (const double x : per_edge) {
    EXPECT_GT(x, 0.85 * per_edge[1]);
    EXPECT_LT(x, 1.15 * per_edge[1]);
  }
}

// Smoothing slides the vertices of an irregular flat grid along the plane; that
// is not roughness, and only the normal part of the displacement counts.
TEST(Roughness, ZeroOnIrregularFlatGrid) {
  SurfaceMesh m;
  std::mt19937_64 rng(5);
  const int k = 12;
  std::vector<SurfaceMesh::Vertex_index> v;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      v.push_back(m.add_vertex(Point(i + 0.3 * test::uniform_pm1(rng), j + 0.3 * test::uniform_pm1(rng), 2.0)));
  for (int i = 0; i + 1 < k; ++i)
    for (int j = 0; j + 1 < k; ++j) {
      const auto a = v[i * k + j], b = v[(i + 1) * k + j], c = v[(i + 1) * k + j + 1], d = v[i * k + j + 1];
      m.add_face(a, b, c);
      m.add_face(a, c, d);
    }
  const RoughnessResult r = roughness(m);
  EXPECT_LT(r.difference.maxCoeff(), 1e-12);  // rounding only
  EXPECT_LT(r.roughness.maxCoeff(), 1e-12);
}

TEST(Roughness, DimensionlessUnderScaling) {
  const SurfaceMesh clean = icosphere(4, 1.0);
  const SurfaceMesh m = test::add_noise(clean, 0.3 * mean_edge_length(clean), 5, [](std::size_t) { return true; });
  const RoughnessResult base = roughness(m, {.window = 0.05});
  ASSERT_GT(base.roughness.mean(), 0.02);
  for (const double s : {1e-3, 1e3}) {
    const RoughnessResult r = roughness(test::scaled(m, s), {.window = 0.05});
    EXPECT_LT((r.roughness - base.roughness).cwiseAbs().maxCoeff(), 1e-9 * base.roughness.maxCoeff()) << s;
    EXPECT_DOUBLE_EQ(r.window_radius, s * base.window_radius);
  }
}

TEST(Roughness, LocalisesNoiseOnHalfTheSphere) {
  const SurfaceMesh clean = icosphere(5, 1.0);
  const double e = mean_edge_length(clean);
  const SurfaceMesh m =
      test::add_noise(clean, 0.2 * e, 3, [&](std::size_t i) { return test::point_of(clean, i).x() > 0.0; });
  // The ball r = 0.1 (about 3 edges) and the default 2-ring window.
  for (const double w : {0.05, 0.0}) {
    const RoughnessResult r = roughness(m, {.window = w});
    // Away from the seam, every noisy vertex is rougher than every clean one.
    double min_noisy = INFINITY, max_clean = 0.0;
    for (auto v : m.vertices()) {
      const double x = test::point_of(clean, v.idx()).x();
      if (x > 0.15) min_noisy = std::min(min_noisy, r.roughness(v.idx()));
      if (x < -0.15) max_clean = std::max(max_clean, r.roughness(v.idx()));
    }
    std::cout << "[roughness half-noisy sphere, window " << w << "] min noisy = " << min_noisy
              << ", max clean = " << max_clean << "\n";
    EXPECT_GT(min_noisy, max_clean) << w;
  }
}

TEST(Roughness, ThreadsGiveBitIdenticalResults) {
  const SurfaceMesh m = test::sample_mesh("dino.off");
  ASSERT_GT(m.number_of_vertices(), 0u);
  for (const double w : {0.0, 0.03}) {
    const RoughnessResult one = roughness(m, {.window = w, .threads = 1});
    const RoughnessResult two = roughness(m, {.window = w, .threads = 2});
    const RoughnessResult four = roughness(m, {.window = w, .threads = 4});
    EXPECT_TRUE(one.roughness == two.roughness);
    EXPECT_TRUE(one.roughness == four.roughness);
  }
}

TEST(Roughness, BadOptionsThrow) {
  const SurfaceMesh m = icosphere(1);
  EXPECT_THROW(roughness(m, {.window = -1.0}), mrf::Error);
  EXPECT_THROW(roughness(m, {.window = NAN}), mrf::Error);
}
