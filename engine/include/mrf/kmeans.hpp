// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file kmeans.hpp
/// k-means clustering of the observations: the initial labelling of Algorithm 1.

#include <cstdint>

#include <Eigen/Core>

#include <mrf/labelling.hpp>

namespace mrf {

struct KMeansOptions {
  /// Lloyd iterations at most; stops earlier when no label changes.
  int max_iterations = 100;
  /// Seed of the k-means++ initialisation; same seed, same result.
  std::uint64_t seed = 0;
  /// Threads the restarts run on (0 = all cores); the result does not depend on it.
  int threads = 1;
  /// k-means++ runs (≥ 1), each from its own seed derived from `seed`; the one
  /// of lowest within-cluster sum of squares is kept. One run can converge to a
  /// poor local minimum (two true clusters merged, one centre on an outlier);
  /// eight cost about eight runs (the sort of a scalar field is shared).
  int restarts = 8;
};

struct KMeansResult {
  /// n labels, renumbered so that label 0 has the smallest mean of the first
  /// attribute component, label C−1 the largest (ties: next components). This
  /// ordering is what makes a median of labels meaningful.
  Labelling labels;
  /// C by d cluster centres, in label order.
  Eigen::MatrixXd centres;
  /// Lloyd iterations performed by the kept run.
  int iterations = 0;
  /// Runs made (KMeansOptions::restarts), the kept one (0-based; run 0 uses
  /// `seed` itself), and its within-cluster sum of squares Σ_i |y_i − mean of i's cluster|².
  int restarts = 1, restart = 0;
  double sum_of_squares = 0.0;
};

/// Lloyd's k-means with k-means++ seeding (Arthur & Vassilvitskii 2007),
/// restarted KMeansOptions::restarts times. No cluster of the result is empty.
/// \param observations n by d matrix, finite
/// \param C            number of clusters, 1 ≤ C ≤ min(255, number of distinct rows)
/// \throws mrf::Error on C out of range, fewer distinct rows than C, or restarts < 1
KMeansResult kmeans(const Eigen::MatrixXd& observations, int C, const KMeansOptions& options = {});

/// Number of distinct rows of the n by d matrix `observations`, counting stops
/// at `enough` (the largest C a caller needs to check).
std::size_t count_distinct_rows(const Eigen::MatrixXd& observations, std::size_t enough);

}  // namespace mrf
