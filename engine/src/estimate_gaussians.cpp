// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/estimate.hpp>

#include <algorithm>
#include <string>

#include <mrf/error.hpp>

namespace mrf {

std::vector<Gaussian> estimate_gaussians(const Eigen::MatrixXd& y, const Labelling& labels, int C,
                                         const GaussianOptions& options, std::vector<std::string>& warnings) {
  const Eigen::Index n = y.rows(), d = y.cols();
  if (static_cast<std::size_t>(n) != labels.size())
    throw Error("observations have " + std::to_string(n) + " rows for " + std::to_string(labels.size()) + " labels");
  if (!(options.variance_floor > 0.0)) throw Error("variance floor must be > 0");
  const std::vector<std::size_t> counts = label_counts(labels, C);

  const Eigen::VectorXd global_mean = y.colwise().mean().transpose();
  const Eigen::MatrixXd centred = y.rowwise() - global_mean.transpose();
  const Eigen::MatrixXd global_cov = centred.transpose() * centred / static_cast<double>(std::max<Eigen::Index>(n, 1));
  const double mean_var = global_cov.diagonal().mean();
  const double eps = options.variance_floor * (mean_var > 0.0 ? mean_var : 1.0);
  const Eigen::MatrixXd floor = eps * Eigen::MatrixXd::Identity(d, d);

  std::vector<Gaussian> out(static_cast<std::size_t>(C), Gaussian{Eigen::VectorXd::Zero(d), Eigen::MatrixXd::Zero(d, d)});
  for (Eigen::Index i = 0; i < n; ++i) out[labels[i]].mean += y.row(i).transpose();
  for (int l = 0; l < C; ++l)
    if (counts[l] > 0) out[l].mean /= static_cast<double>(counts[l]);
  Eigen::VectorXd r(d);
  for (Eigen::Index i = 0; i < n; ++i) {
    r.noalias() = y.row(i).transpose() - out[labels[i]].mean;
    out[labels[i]].covariance.noalias() += r * r.transpose();
  }
  for (int l = 0; l < C; ++l) {
    if (counts[l] == 0) {
      warnings.push_back("label " + std::to_string(l) + " has no site; its Gaussian is that of all observations");
      out[l] = Gaussian{global_mean, global_cov + floor};
      continue;
    }
    out[l].covariance = out[l].covariance / static_cast<double>(counts[l]) + floor;
  }
  return out;
}

}  // namespace mrf
