// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/contrast_weights.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include <mrf/error.hpp>
#include <mrf/format.hpp>

namespace mrf {

ContrastWeightResult contrast_weights(const SiteGraph& graph, const Eigen::MatrixXd& y,
                                      const ContrastWeightOptions& options) {
  if (static_cast<std::size_t>(y.rows()) != graph.size() || y.cols() == 0)
    throw Error("contrast_weights: the observations are " + std::to_string(y.rows()) + " by " +
                std::to_string(y.cols()) + ", expected " + std::to_string(graph.size()) + " rows (one per site)");
  if (!y.allFinite()) throw Error("contrast_weights: an observation is not finite");
  if (!(options.sigma >= 0.0) || !std::isfinite(options.sigma))
    throw Error("contrast_weights: sigma " + format_number(options.sigma) + " is not a finite number >= 0");

  const auto d2 = [&](SiteIndex s, SiteIndex t) { return (y.row(s) - y.row(t)).squaredNorm(); };
  ContrastWeightResult out;
  std::vector<double>& pw = out.weights.pairs;
  std::vector<double>& tw = out.weights.triples;
  pw.reserve(graph.pairs().size());
  tw.reserve(graph.triples().size());
  // First the squared differences (a triple's largest), then their mean, then the weights.
  double sum = 0.0;
  for (const Pair& p : graph.pairs()) {
    pw.push_back(d2(p[0], p[1]));
    sum += pw.back();
  }
  for (const Triple& c : graph.triples()) {
    const double a = d2(c[0], c[1]), b = d2(c[1], c[2]), e = d2(c[2], c[0]);
    tw.push_back(std::max({a, b, e}));
    sum += a + b + e;
  }
  const double count = static_cast<double>(pw.size() + 3 * tw.size());
  const double sigma2 = options.sigma > 0.0 ? options.sigma * options.sigma : count > 0 ? sum / count : 0.0;
  if (!(sigma2 > 0.0) || !std::isfinite(sigma2)) {
    std::fill(pw.begin(), pw.end(), 1.0);
    std::fill(tw.begin(), tw.end(), 1.0);
    return out;
  }
  out.sigma = std::sqrt(sigma2);
  for (double& w : pw) w = std::exp(-w / (2.0 * sigma2));
  for (double& w : tw) w = std::exp(-w / (2.0 * sigma2));
  return out;
}

}  // namespace mrf
