// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/estimate_model.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Cholesky>

#include <mrf/energy.hpp>
#include <mrf/error.hpp>

#include <mrf/detail/parallel.hpp>

#include "clique_relations.hpp"

namespace mrf {
namespace {

// q with P(Z > q) = p for a standard normal Z (0 < p ≤ 1/2), by bisection.
double normal_upper_quantile(double p) {
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(mid / std::numbers::sqrt2) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// spatial's α, β: every α = alpha1 (or the caller's); β (β₂) by
// pseudo-likelihood with α held, on the filtered per-site maximum-likelihood
// classification under the Gaussians (a field as noisy as the data make it,
// unlike the smoothed k-means labels, whose β would be ridge-bounded and
// over-smooth), then scaled and raised to the island bound.
void estimate_spatial_prior(const SiteGraph& graph, const Eigen::MatrixXd& y, int C, const EstimationOptions& o,
                            const EstimationInputs& in, EstimatedModel& out) {
  const std::size_t n = graph.size();
  PseudoLikelihoodOptions po = o.pseudo_likelihood;
  const std::vector<double> alpha = o.alpha.value_or(std::vector<double>(static_cast<std::size_t>(C), po.alpha1));
  po.alpha = alpha;
  // The classification by fixed chunks of sites, on threads: a site's
  // log-densities do not depend on the other rows given with them, and the
  // n-by-C table is never held whole (its fresh memory costs more than the
  // densities).
  Labelling cls(n);
  const std::vector<Gaussian>& gaussians = out.model.gaussians;
  if (n == 0) gaussian_log_densities(y, gaussians);  // its checks of the components
  constexpr std::size_t chunk = std::size_t{1} << 14;
  const std::size_t workers = detail::worker_count(in.threads, detail::chunk_count(n, chunk));
  detail::for_chunks(n, chunk, workers, [&](std::size_t begin, std::size_t end, std::size_t, std::size_t) {
    const auto rows = static_cast<Eigen::Index>(end - begin);
    const Eigen::MatrixXd logd = gaussian_log_densities(y.middleRows(static_cast<Eigen::Index>(begin), rows), gaussians);
    for (Eigen::Index r = 0; r < rows; ++r) {
      int best = 0;
      for (int l = 1; l < C; ++l)
        if (logd(r, l) - alpha[l] > logd(r, best) - alpha[best]) best = l;
      cls[begin + static_cast<std::size_t>(r)] = static_cast<Label>(best);
    }
  });
  cls = filter_labels(graph, std::move(cls), C, in.filter, in.filter_passes, in.threads);
  PriorEstimate& prior = out.report.prior;
  prior = estimate_prior_mpl(graph, cls, C, po);
  double scale = o.spatial_beta_scale;
  if (o.spatial_island_bound)
    scale *= island_scale(graph, out.model.gaussians, prior.beta * scale, prior.beta2 * scale);
  prior.beta *= scale;
  prior.beta2 *= scale;
  out.report.beta_scale = scale;
  out.model.alpha = alpha;
}

}  // namespace

// A site of label a inside a region of a becomes a single-site island of label
// b when its observation favours b by more than the prior cost of standing
// alone, 2βA_s + 2β₂B_s (A_s, B_s: the site's 3- and 2-site clique counts,
// or their weights on a weighted graph, summed over its neighbours). With y_s ~ N(μ_a, Σ_a) the log-likelihood gain
// is about δZ − δ²/2, δ the Mahalanobis distance of μ_b from μ_a, so the chance
// is P(Z > t/δ + δ/2) at cost t. The factor makes the median site's cost at
// least δ(q − δ/2) for every ordered pair, q = the normal quantile of 1/n:
// about one island expected in the whole graph, whatever its size (the
// estimate's β leaves islands at a rate per site, so their number grows with n).
double island_scale(const SiteGraph& graph, const std::vector<Gaussian>& gaussians, double beta, double beta2) {
  const std::size_t n = graph.size();
  if (n < 2 || gaussians.size() < 2) return 1.0;
  std::vector<double> cost;
  cost.reserve(n);
  detail::with_relations(graph, [&](const auto* relations) {
    for (SiteIndex s = 0; s < n; ++s) {
      double a = 0.0, b = 0.0;
      for (std::uint32_t e = graph.neighbour_offsets()[s]; e < graph.neighbour_offsets()[s + 1]; ++e)
        a += relations[e].triples, b += relations[e].pairs;
      if (a + b > 0.0) cost.push_back(2.0 * beta * a + 2.0 * beta2 * b);
    }
  });
  if (cost.empty()) return 1.0;
  std::nth_element(cost.begin(), cost.begin() + static_cast<std::ptrdiff_t>(cost.size() / 2), cost.end());
  const double median = cost[cost.size() / 2];
  if (!(median > 0.0)) return 1.0;
  const double q = normal_upper_quantile(1.0 / static_cast<double>(n));
  double need = 0.0;
  for (std::size_t a = 0; a < gaussians.size(); ++a) {
    const auto ldlt = gaussians[a].covariance.ldlt();
    for (std::size_t b = 0; b < gaussians.size(); ++b) {
      if (a == b) continue;
      const Eigen::VectorXd d = gaussians[b].mean - gaussians[a].mean;
      const double delta = std::sqrt(std::max(0.0, d.dot(ldlt.solve(d))));
      need = std::max(need, delta * (q - delta / 2.0));
    }
  }
  return std::max(1.0, need / median);
}

EstimatedModel estimate_model(const SiteGraph& graph, const Eigen::MatrixXd& y, const Labelling& labels, int C,
                              const EstimationOptions& o, const EstimationInputs& in) {
  if (o.alpha && static_cast<int>(o.alpha->size()) != C)
    throw Error("alpha has " + std::to_string(o.alpha->size()) + " values for " + std::to_string(C) + " labels");
  if (!(o.spatial_beta_scale > 0.0) || !std::isfinite(o.spatial_beta_scale))
    throw Error("spatial beta scale must be > 0");
  EstimatedModel out;
  out.model.observation = in.observation;
  switch (resolve_estimation(o.strategy)) {
    case Estimation::em: {
      // μ, Σ and α = −ln w from the mixture; β by pseudo-likelihood on the
      // filtered field with α held at the value the labelling will use.
      if (!in.mixture || static_cast<int>(in.mixture->weights.size()) != C)
        throw Error("estimation em needs the mixture of the " + std::to_string(C) + " labels");
      out.model.gaussians = in.mixture->gaussians;
      std::vector<double> alpha(static_cast<std::size_t>(C));
      for (int l = 0; l < C; ++l) alpha[l] = -std::log(in.mixture->weights[l]);
      out.model.alpha = o.alpha.value_or(alpha);
      PseudoLikelihoodOptions po = o.pseudo_likelihood;
      po.alpha = out.model.alpha;
      out.report.prior = estimate_prior_mpl(graph, labels, C, po);
      break;
    }
    case Estimation::spatial:
      out.model.gaussians = estimate_gaussians(y, labels, C, o.gaussian, out.report.warnings);
      estimate_spatial_prior(graph, y, C, o, in, out);
      break;
    default:  // paper, and the first model of ice
      out.model.gaussians = estimate_gaussians(y, labels, C, o.gaussian, out.report.warnings);
      out.report.prior = estimate_prior(graph, labels, C, o.derin_elliott);
      out.model.alpha = o.alpha.value_or(out.report.prior.alpha);
      break;
  }
  out.model.beta = o.beta.value_or(out.report.prior.beta);
  out.model.beta2 = o.beta2.value_or(out.report.prior.beta2);
  return out;
}

}  // namespace mrf
