// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/kmeans.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/random.hpp>

#include "test_support.hpp"

using namespace mrf;

TEST(KMeans, SeparatesWellSeparatedClustersAndOrdersByMean) {
  // Three clusters at 10, -5, 3 (listed out of order), spread 0.1.
  const std::vector<double> centres = {10.0, -5.0, 3.0};
  Labelling truth;
  for (int i = 0; i < 300; ++i) truth.push_back(static_cast<Label>(i % 3));
  const Eigen::MatrixXd y = test::planted_observations(truth, centres, 0.1, 3);
  const KMeansResult r = kmeans(y, 3, {100, 42});
  // Ordered by mean: -5 -> 0, 3 -> 1, 10 -> 2.
  const Label expect[3] = {2, 0, 1};
  for (int i = 0; i < 300; ++i) ASSERT_EQ(r.labels[i], expect[truth[i]]) << i;
  EXPECT_NEAR(r.centres(0, 0), -5.0, 0.05);
  EXPECT_NEAR(r.centres(1, 0), 3.0, 0.05);
  EXPECT_NEAR(r.centres(2, 0), 10.0, 0.05);
}

TEST(KMeans, VectorObservations) {
  Eigen::MatrixXd y(200, 2);
  test::Normal normal(9);
  for (int i = 0; i < 200; ++i) {
    const double cx = i < 100 ? 0.0 : 1.0, cy = i < 100 ? 5.0 : -5.0;
    y(i, 0) = cx + 0.05 * normal();
    y(i, 1) = cy + 0.05 * normal();
  }
  const KMeansResult r = kmeans(y, 2, {100, 1});
  for (int i = 0; i < 200; ++i) ASSERT_EQ(r.labels[i], i < 100 ? 0 : 1);
}

TEST(KMeans, SameSeedSameResult) {
  Labelling truth(500);
  for (int i = 0; i < 500; ++i) truth[i] = static_cast<Label>(i % 4);
  const Eigen::MatrixXd y = test::planted_observations(truth, {0, 1, 2, 3}, 0.8, 4);
  EXPECT_EQ(kmeans(y, 4, {100, 7}).labels, kmeans(y, 4, {100, 7}).labels);
}

TEST(KMeans, RejectsImpossibleC) {
  Eigen::MatrixXd y(4, 1);
  y << 1, 1, 2, 2;
  EXPECT_THROW(kmeans(y, 0), Error);
  EXPECT_THROW(kmeans(y, 5), Error);
  EXPECT_THROW(kmeans(y, 3), Error);  // only 2 distinct values
  EXPECT_NO_THROW(kmeans(y, 2));
  y(0, 0) = std::nan("");
  EXPECT_THROW(kmeans(y, 2), Error);
}

namespace {

// Scalar fields the 1-D fast path must handle: smooth, heavy-tailed (the
// bucket sort's crowded buckets), and with many ties.
Eigen::MatrixXd scalar_field(int kind, Eigen::Index n) {
  Eigen::MatrixXd y(n, 1);
  SplitMix64 r(11 + kind);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double u = r.uniform();
    y(i, 0) = kind == 0   ? std::sin(0.001 * static_cast<double>(i)) + 0.3 * u
              : kind == 1 ? std::pow(u + 1e-12, -2.0)
                          : std::floor(10.0 * u);
  }
  return y;
}

}  // namespace

// The scalar path (sorted iterations, bucket sort) against the generic path,
// which it must reproduce: a zero second column changes no distance.
TEST(KMeans, ScalarPathMatchesGenericLloyd) {
  for (const Eigen::Index n : {Eigen::Index{3000}, Eigen::Index{150000}}) {  // both sides of 2^17
    for (int kind = 0; kind < 3; ++kind) {
      const Eigen::MatrixXd y = scalar_field(kind, n);
      Eigen::MatrixXd y2 = Eigen::MatrixXd::Zero(n, 2);
      y2.col(0) = y.col(0);
      for (int C : {2, 3, 5}) {
        const KMeansResult a = kmeans(y, C, {100, 3}), b = kmeans(y2, C, {100, 3});
        Eigen::Index differ = 0;
        for (Eigen::Index i = 0; i < n; ++i) differ += a.labels[i] != b.labels[i];
        EXPECT_EQ(differ, 0) << "n " << n << " kind " << kind << " C " << C;
        for (int c = 0; c < C; ++c)
          EXPECT_NEAR(a.centres(c, 0), b.centres(c, 0), 1e-9 * (1.0 + std::abs(b.centres(c, 0))));
      }
    }
  }
}

// A converged result is a fixed point of Lloyd's map: every centre is the
// mean of its values, every value is nearest to its own centre.
TEST(KMeans, ScalarResultIsLloydFixedPoint) {
  for (int kind = 0; kind < 3; ++kind) {
    const Eigen::MatrixXd y = scalar_field(kind, 20000);
    const int C = 4;
    const KMeansResult r = kmeans(y, C, {1000, 5});
    ASSERT_LT(r.iterations, 1000);
    std::vector<double> sum(C, 0.0);
    std::vector<int> count(C, 0);
    for (Eigen::Index i = 0; i < y.rows(); ++i) {
      const double v = y(i, 0);
      sum[r.labels[i]] += v, ++count[r.labels[i]];
      for (int c = 0; c < C; ++c)
        ASSERT_LE(std::abs(v - r.centres(r.labels[i], 0)), std::abs(v - r.centres(c, 0)) * (1 + 1e-12) + 1e-12)
            << "kind " << kind << " row " << i;
    }
    for (int c = 0; c < C; ++c) {
      ASSERT_GT(count[c], 0);
      EXPECT_NEAR(r.centres(c, 0), sum[c] / count[c], 1e-9 * (1.0 + std::abs(r.centres(c, 0))));
    }
  }
}

TEST(KMeans, SameResultOnAnyNumberOfThreads) {
  // Above 2^17 values the Lloyd passes run (in chunks of 65,536 values) before
  // the sorted iterations take over.
  const Eigen::Index n = 200000;
  Eigen::MatrixXd y(n, 1);
  SplitMix64 rng(17);
  for (Eigen::Index i = 0; i < n; ++i) y(i, 0) = static_cast<double>(i % 4) + 1.3 * (rng.uniform() - 0.5);
  KMeansOptions o;
  o.seed = 2;
  o.threads = 1;
  const KMeansResult one = kmeans(y, 4, o);
  EXPECT_GT(one.iterations, 1);
  for (int threads : {2, 3, 0}) {
    o.threads = threads;
    const KMeansResult many = kmeans(y, 4, o);
    EXPECT_EQ(many.labels, one.labels) << threads;
    EXPECT_EQ(many.centres, one.centres) << threads;
    EXPECT_EQ(many.iterations, one.iterations) << threads;
    EXPECT_EQ(many.restart, one.restart) << threads;  // restarts run on the threads: the same one is kept
    EXPECT_EQ(many.sum_of_squares, one.sum_of_squares) << threads;
  }
  // The centres are the means of their clusters (one more Lloyd step would not move them).
  for (int c = 0; c < 4; ++c) {
    double sum = 0.0;
    std::size_t count = 0;
    for (Eigen::Index i = 0; i < n; ++i)
      if (one.labels[static_cast<std::size_t>(i)] == c) sum += y(i, 0), ++count;
    ASSERT_GT(count, 0u);
    EXPECT_NEAR(one.centres(c, 0), sum / static_cast<double>(count), 1e-9) << c;
  }
}

// The Lloyd passes over large scalar fields take two chunks of 65,536 values
// at a time: an odd number of chunks, a short last chunk and every C with a
// kernel of its own (1 to 8) or without (9) give the labels of the generic
// path, on one thread and on three.
TEST(KMeans, LloydPassesMatchGenericLloydOnAnyChunkLayout) {
  const Eigen::Index chunk = Eigen::Index{1} << 16;
  for (const Eigen::Index n : {2 * chunk + 5, 3 * chunk + 1234, 4 * chunk}) {
    Eigen::MatrixXd y(n, 1);
    SplitMix64 rng(static_cast<std::uint64_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) y(i, 0) = static_cast<double>(i % 9) + 2.5 * (rng.uniform() - 0.5);
    Eigen::MatrixXd y2 = Eigen::MatrixXd::Zero(n, 2);
    y2.col(0) = y.col(0);
    for (const int C : {1, 3, 8, 9}) {
      KMeansOptions o;
      o.seed = 5;
      o.restarts = 1;
      o.max_iterations = 12;  // passes only: the sorted iterations start later at this size
      const KMeansResult generic = kmeans(y2, C, o);
      for (const int threads : {1, 3}) {
        o.threads = threads;
        const KMeansResult r = kmeans(y, C, o);
        Eigen::Index differ = 0;
        for (Eigen::Index i = 0; i < n; ++i) differ += r.labels[i] != generic.labels[i];
        EXPECT_EQ(differ, 0) << "n " << n << " C " << C << " threads " << threads;
        EXPECT_EQ(r.iterations, generic.iterations) << "n " << n << " C " << C;
        for (int c = 0; c < C; ++c)
          EXPECT_NEAR(r.centres(c, 0), generic.centres(c, 0), 1e-9 * (1.0 + std::abs(generic.centres(c, 0))));
      }
    }
  }
}
