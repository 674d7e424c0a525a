// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/estimate.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>
#include <utility>

#include <Eigen/Cholesky>

#include <mrf/error.hpp>

#include "neighbourhood_counts.hpp"

namespace mrf {
namespace {

// Sites of the same label and neighbourhood sums, pooled.
struct Config {
  int label;
  double weight;
  std::vector<double> a, b;  // 2 A_l, 2 B_l
};

// The pooled configurations, keys (label, A_1..A_C, B_1..B_C): the exact sums,
// integer counts on an unweighted graph.
std::vector<Config> pool_configurations(const SiteGraph& graph, const Labelling& labels, int C) {
  std::unordered_map<std::vector<double>, std::size_t, detail::ConfigurationHash> pooled;
  std::vector<double> key(static_cast<std::size_t>(2 * C + 1));
  for (SiteIndex s = 0; s < graph.size(); ++s) {
    key[0] = labels[s];
    detail::neighbourhood_sums(graph, labels, C, s, key.data() + 1);
    ++pooled[key];
  }
  std::vector<Config> configs;
  configs.reserve(pooled.size());
  for (const auto& [k, count] : pooled) {
    Config c{static_cast<int>(k[0]), static_cast<double>(count), std::vector<double>(static_cast<std::size_t>(C)),
             std::vector<double>(static_cast<std::size_t>(C))};
    for (int l = 0; l < C; ++l) c.a[l] = 2.0 * k[1 + l], c.b[l] = 2.0 * k[1 + C + l];
    configs.push_back(std::move(c));
  }
  return configs;
}

}  // namespace

PriorEstimate estimate_prior_mpl(const SiteGraph& graph, const Labelling& labels, int C,
                                 const PseudoLikelihoodOptions& options) {
  check_labelling_size(labels, graph.size());
  if (options.alpha && static_cast<int>(options.alpha->size()) != C)
    throw Error("pseudo-likelihood: " + std::to_string(options.alpha->size()) + " fixed alpha values for " +
                std::to_string(C) + " labels");
  if (!(options.ridge > 0.0)) throw Error("pseudo-likelihood: ridge must be > 0");
  const std::vector<std::size_t> counts = label_counts(labels, C);
  const bool has3 = !graph.triples().empty(), has2 = !graph.pairs().empty();
  const bool free_alpha = !options.alpha;
  const int n_alpha = free_alpha ? C - 1 : 0;
  const int col3 = has3 ? n_alpha : -1, col2 = has2 ? n_alpha + (has3 ? 1 : 0) : -1;
  const int p = n_alpha + (has3 ? 1 : 0) + (has2 ? 1 : 0);

  PriorEstimate est;
  est.method = PriorMethod::pseudo_likelihood;
  est.alpha = free_alpha ? std::vector<double>(static_cast<std::size_t>(C), options.alpha1) : *options.alpha;
  std::vector<double> offset(static_cast<std::size_t>(C), 0.0);  // −α_l of the fixed α
  if (free_alpha)
    offset[0] = -options.alpha1;
  else
    for (int l = 0; l < C; ++l) offset[l] = -(*options.alpha)[l];
  if (graph.size() == 0 || C < 2 || p == 0) return est;

  // Pool sites by (label, A_1..A_C, B_1..B_C).
  std::vector<Config> configs = pool_configurations(graph, labels, C);
  // Deterministic summation order whatever the hash map's.
  std::sort(configs.begin(), configs.end(), [](const Config& x, const Config& y) {
    if (x.label != y.label) return x.label < y.label;
    if (x.a != y.a) return x.a < y.a;
    return x.b < y.b;
  });
  est.groups = configs.size();
  const double n = static_cast<double>(graph.size());

  // Feature j of label l: −δ(l, j+1) for the free α, 2A_l for β, 2B_l for β₂.
  auto feature = [&](const Config& c, int l, Eigen::VectorXd& f) {
    f.setZero();
    if (free_alpha && l > 0) f[l - 1] = -1.0;
    if (col3 >= 0) f[col3] = c.a[l];
    if (col2 >= 0) f[col2] = c.b[l];
  };
  // ln PL (not divided by n); with grad and hess when asked (data part only).
  Eigen::VectorXd f(p), mean(p), eta(C), prob(C);
  auto evaluate = [&](const Eigen::VectorXd& theta, Eigen::VectorXd* grad, Eigen::MatrixXd* hess) {
    double lpl = 0.0;
    if (grad) grad->setZero(p);
    if (hess) hess->setZero(p, p);
    for (const Config& c : configs) {
      for (int l = 0; l < C; ++l) {
        feature(c, l, f);
        eta[l] = offset[l] + theta.dot(f);
      }
      const double m = eta.maxCoeff();
      prob = (eta.array() - m).exp();
      const double z = prob.sum();
      prob /= z;
      lpl += c.weight * (eta[c.label] - m - std::log(z));
      if (!grad) continue;
      mean.setZero();
      for (int l = 0; l < C; ++l) {
        feature(c, l, f);
        mean += prob[l] * f;
        if (hess) hess->noalias() -= c.weight * prob[l] * f * f.transpose();
      }
      feature(c, c.label, f);
      *grad += c.weight * (f - mean);
      if (hess) hess->noalias() += c.weight * mean * mean.transpose();
    }
    return lpl;
  };
  const double rho = options.ridge;
  auto objective = [&](const Eigen::VectorXd& theta, double lpl) { return lpl / n - 0.5 * rho * theta.squaredNorm(); };

  Eigen::VectorXd theta = Eigen::VectorXd::Zero(p), grad(p);
  Eigen::MatrixXd hess(p, p);
  double lpl = evaluate(theta, &grad, &hess);
  for (int it = 1; it <= options.max_iterations; ++it) {
    const Eigen::VectorXd g = grad / n - rho * theta;
    if (g.cwiseAbs().maxCoeff() < options.tolerance) break;
    const Eigen::MatrixXd h = -(hess / n) + rho * Eigen::MatrixXd::Identity(p, p);  // positive definite
    const Eigen::VectorXd step = h.ldlt().solve(g);
    const double f0 = objective(theta, lpl);
    double t = 1.0;
    Eigen::VectorXd next = theta + step;
    double lpl_next = evaluate(next, nullptr, nullptr);
    while (objective(next, lpl_next) < f0 + 1e-4 * t * g.dot(step) && t > 1e-10) {
      t *= 0.5;
      next = theta + t * step;
      lpl_next = evaluate(next, nullptr, nullptr);
    }
    est.iterations = it;
    if (!(objective(next, lpl_next) >= f0)) break;  // no ascent left (rounding)
    theta = next;
    lpl = evaluate(theta, &grad, &hess);
    if ((t * step).cwiseAbs().maxCoeff() < 1e-12) break;
  }
  est.log_pseudo_likelihood = lpl;
  if (free_alpha)
    for (int l = 1; l < C; ++l) est.alpha[l] = theta[l - 1];
  if (col3 >= 0) est.beta = theta[col3];
  if (col2 >= 0) est.beta2 = theta[col2];

  // Where the ridge rather than the data holds a parameter: the data's
  // curvature (per site) is not well above ρ.
  evaluate(theta, &grad, &hess);
  for (int col : {col3, col2}) {
    if (col < 0) continue;
    if (-hess(col, col) / n < 10.0 * rho)
      est.warnings.push_back(std::string("pseudo-likelihood: the label field is almost perfectly predicted by its "
                                         "neighbourhoods; ") +
                             (col == col3 ? "beta" : "beta2") + " = " + std::to_string(theta[col]) +
                             " is bounded by the ridge, not by the data");
  }
  if (free_alpha)
    for (int l = 0; l < C; ++l)
      if (counts[l] == 0)
        est.warnings.push_back("pseudo-likelihood: label " + std::to_string(l) +
                               " never occurs; its alpha is bounded by the ridge");
  return est;
}

}  // namespace mrf
