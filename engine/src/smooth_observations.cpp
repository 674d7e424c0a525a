// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/smooth_observations.hpp>

#include <string>

#include <mrf/error.hpp>

namespace mrf {

Eigen::MatrixXd smooth_observations(const SiteGraph& graph, const Eigen::MatrixXd& y, int passes) {
  const std::size_t n = graph.size();
  if (static_cast<std::size_t>(y.rows()) != n)
    throw Error("observations have " + std::to_string(y.rows()) + " rows for " + std::to_string(n) + " sites");
  if (passes < 0) throw Error("smoothing passes must be >= 0");
  Eigen::MatrixXd smooth = y, next(y.rows(), y.cols());
  for (int pass = 0; pass < passes; ++pass) {
    // Column by column on plain arrays (column-major storage): a row
    // expression per site would allocate.
    for (Eigen::Index j = 0; j < y.cols(); ++j) {
      const double* from = smooth.col(j).data();
      double* to = next.col(j).data();
      for (SiteIndex s = 0; s < n; ++s) {
        double sum = from[s];
        for (SiteIndex t : graph.neighbours(s)) sum += from[t];
        to[s] = sum / static_cast<double>(1 + graph.degree(s));
      }
    }
    smooth.swap(next);
  }
  return smooth;
}

}  // namespace mrf
