// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mixture.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <mrf/error.hpp>
#include <mrf/kmeans.hpp>

namespace mrf {

Eigen::MatrixXd gaussian_log_densities(const Eigen::MatrixXd& y, const std::vector<Gaussian>& gaussians) {
  const Eigen::Index n = y.rows(), d = y.cols();
  const int C = static_cast<int>(gaussians.size());
  Eigen::MatrixXd out(n, C);
  for (int l = 0; l < C; ++l) {
    const Gaussian& g = gaussians[static_cast<std::size_t>(l)];
    if (g.mean.size() != d || g.covariance.rows() != d || g.covariance.cols() != d)
      throw Error("component " + std::to_string(l) + " has dimension " + std::to_string(g.mean.size()) +
                  " for observations of dimension " + std::to_string(d));
    const Eigen::LLT<Eigen::MatrixXd> llt(g.covariance);
    if (llt.info() != Eigen::Success || !g.covariance.allFinite() || !g.mean.allFinite())
      throw Error("component " + std::to_string(l) + ": covariance is not positive definite");
    const double log_norm = 0.5 * static_cast<double>(d) * std::log(2.0 * std::numbers::pi) +
                            llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
    if (d == 1) {
      const double mu = g.mean[0], inv = 1.0 / g.covariance(0, 0);
      out.col(l) = -0.5 * (y.col(0).array() - mu).square() * inv - log_norm;
    } else {
      Eigen::MatrixXd r = (y.rowwise() - g.mean.transpose()).transpose();  // d by n
      llt.matrixL().solveInPlace(r);
      out.col(l) = -0.5 * r.colwise().squaredNorm().transpose().array() - log_norm;
    }
  }
  return out;
}

namespace {

// Orders components like kmeans: by mean, first component first.
std::vector<int> mean_order(const std::vector<Gaussian>& g) {
  std::vector<int> order(g.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const Eigen::VectorXd &ma = g[static_cast<std::size_t>(a)].mean, &mb = g[static_cast<std::size_t>(b)].mean;
    for (Eigen::Index j = 0; j < ma.size(); ++j)
      if (ma[j] != mb[j]) return ma[j] < mb[j];
    return false;
  });
  return order;
}

}  // namespace

MixtureResult fit_mixture(const Eigen::MatrixXd& y, const Labelling& initial, int C, const MixtureOptions& o) {
  const Eigen::Index n = y.rows(), d = y.cols();
  if (n < 1 || d < 1) throw Error("mixture: no observations");
  if (static_cast<std::size_t>(n) != initial.size())
    throw Error("mixture: " + std::to_string(initial.size()) + " initial labels for " + std::to_string(n) +
                " observations");
  if (C < 1 || C > max_labels) throw Error("mixture: number of components must be in [1, 255], got " + std::to_string(C));
  if (o.max_iterations < 0) throw Error("mixture: max_iterations must be >= 0");
  if (!y.allFinite()) throw Error("mixture: observations must be finite");

  MixtureResult r;
  r.gaussians = estimate_gaussians(y, initial, C, o.gaussian, r.warnings);
  const std::vector<std::size_t> counts = label_counts(initial, C);
  const double nd = static_cast<double>(n), min_weight = 0.5 / nd;
  r.weights.resize(static_cast<std::size_t>(C));
  for (int l = 0; l < C; ++l) r.weights[l] = std::max(static_cast<double>(counts[l]) / nd, min_weight);

  // Variance floor ε, as in estimate_gaussians.
  const Eigen::VectorXd global_mean = y.colwise().mean().transpose();
  const double mean_var = (y.rowwise() - global_mean.transpose()).array().square().colwise().sum().mean() / nd;
  const double eps = o.gaussian.variance_floor * (mean_var > 0.0 ? mean_var : 1.0);

  Eigen::MatrixXd resp(n, C);
  Eigen::MatrixXd t(C, n);  // per site, contiguous: ln w_l + ln N, then r_sl
  // Posterior responsibilities and the log-likelihood at the current parameters.
  auto e_step = [&]() {
    t = gaussian_log_densities(y, r.gaussians).transpose();
    for (int l = 0; l < C; ++l) t.row(l).array() += std::log(r.weights[l]);
    double ll = 0.0;
    for (Eigen::Index s = 0; s < n; ++s) {
      double* v = t.col(s).data();
      double m = v[0];
      for (int l = 1; l < C; ++l) m = std::max(m, v[l]);
      double sum = 0.0;
      for (int l = 0; l < C; ++l) sum += v[l] = std::exp(v[l] - m);
      ll += m + std::log(sum);
      const double inv = 1.0 / sum;
      for (int l = 0; l < C; ++l) v[l] *= inv;
    }
    resp = t.transpose();
    return ll;
  };

  double ll = e_step();
  std::vector<bool> held(static_cast<std::size_t>(C), false);
  for (int it = 1; it <= o.max_iterations; ++it) {
    // M-step.
    const Eigen::VectorXd mass = resp.colwise().sum().transpose();
    for (int l = 0; l < C; ++l) {
      Gaussian& g = r.gaussians[static_cast<std::size_t>(l)];
      const double w = mass[l] / nd;
      if (w < min_weight || mass[l] <= 0.0) {
        // Keep the component where it is, at the smallest weight.
        r.weights[l] = min_weight;
        held[static_cast<std::size_t>(l)] = true;
        continue;
      }
      r.weights[l] = w;
      g.mean = (resp.col(l).transpose() * y).transpose() / mass[l];
      const Eigen::MatrixXd c = y.rowwise() - g.mean.transpose();
      g.covariance = (c.transpose() * resp.col(l).asDiagonal() * c) / mass[l];
      // Floor the eigenvalues at ε (not + ε: the fixed point stays the maximum
      // likelihood estimate whenever the floor is inactive).
      if (d == 1) {
        g.covariance(0, 0) = std::max(g.covariance(0, 0), eps);
      } else {
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(g.covariance);
        g.covariance = eig.eigenvectors() * eig.eigenvalues().cwiseMax(eps).asDiagonal() *
                       eig.eigenvectors().transpose();
      }
    }
    const double total = std::accumulate(r.weights.begin(), r.weights.end(), 0.0);
    for (double& w : r.weights) w /= total;
    const double next = e_step();
    r.iterations = it;
    const double gain = next - ll;
    ll = next;
    if (std::abs(gain) <= o.tolerance * nd) {
      r.converged = true;
      break;
    }
  }
  for (int l = 0; l < C; ++l)
    if (held[static_cast<std::size_t>(l)])
      r.warnings.push_back("mixture: component " + std::to_string(l) + " vanished; its weight is held at 1/(2n)");
  if (!r.converged && o.max_iterations > 0)
    r.warnings.push_back("mixture: EM stopped after " + std::to_string(r.iterations) +
                         " iterations without reaching the tolerance");
  r.log_likelihood = ll;

  // Label order of kmeans, and the most probable component of each site.
  const std::vector<int> order = mean_order(r.gaussians);
  std::vector<Gaussian> g(static_cast<std::size_t>(C));
  std::vector<double> w(static_cast<std::size_t>(C));
  std::vector<Label> rank(static_cast<std::size_t>(C));
  for (int k = 0; k < C; ++k) {
    g[k] = r.gaussians[static_cast<std::size_t>(order[k])];
    w[k] = r.weights[static_cast<std::size_t>(order[k])];
    rank[static_cast<std::size_t>(order[k])] = static_cast<Label>(k);
  }
  r.labels.resize(static_cast<std::size_t>(n));
  for (Eigen::Index s = 0; s < n; ++s) {
    Eigen::Index best = 0;
    resp.row(s).maxCoeff(&best);
    r.labels[static_cast<std::size_t>(s)] = rank[static_cast<std::size_t>(best)];
  }
  r.gaussians = std::move(g);
  r.weights = std::move(w);
  return r;
}

MixtureResult fit_mixture(const Eigen::MatrixXd& y, int C, const MixtureOptions& o) {
  return fit_mixture(y, kmeans(y, C, KMeansOptions{100, o.seed}).labels, C, o);
}

}  // namespace mrf
