#pragma once
/// \file kmeans.hpp
/// k-means clustering of the observations: the initial labelling of Algorithm 1.

#include <cstdint>

#include <Eigen/Core>

#include <mrf/labeling.hpp>

namespace mrf {

struct KMeansOptions {
  /// Lloyd iterations at most; stops earlier when no label changes.
  int max_iterations = 100;
  /// Seed of the k-means++ initialisation; same seed, same result.
  std::uint64_t seed = 0;
  /// Threads for the Lloyd passes over large scalar fields (0 = all cores);
  /// the result does not depend on it.
  int threads = 1;
};

struct KMeansResult {
  /// n labels, renumbered so that label 0 has the smallest mean of the first
  /// attribute component, label C−1 the largest (ties: next components). This
  /// ordering is what makes a median of labels meaningful.
  Labeling labels;
  /// C by d cluster centres, in label order.
  Eigen::MatrixXd centres;
  /// Lloyd iterations performed.
  int iterations = 0;
};

/// Lloyd's k-means with k-means++ seeding (Arthur & Vassilvitskii 2007).
/// \param observations n by d matrix, finite
/// \param C            number of clusters, 1 ≤ C ≤ min(255, number of distinct rows)
/// \throws mrf::Error on C out of range or fewer distinct rows than C
KMeansResult kmeans(const Eigen::MatrixXd& observations, int C, const KMeansOptions& options = {});

/// Number of distinct rows of the n by d matrix `observations`, counting stops
/// at `enough` (the largest C a caller needs to check).
std::size_t count_distinct_rows(const Eigen::MatrixXd& observations, std::size_t enough);

}  // namespace mrf
