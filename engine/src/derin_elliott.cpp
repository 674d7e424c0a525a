// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/estimate.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>

#include <Eigen/QR>

#include <mrf/error.hpp>

#include "neighbourhood_counts.hpp"

namespace mrf {

namespace {

// The distinct neighbourhood configurations (A_1..A_C, B_1..B_C) of the sites
// with neighbours, in lexicographic order, and per configuration the number of
// sites of each label: everything the equations (17) need, gathered in one
// pass over the sites, so each attempt and label pair costs a pass over the
// configurations (a few hundred) instead of one over the sites.
//
// On a weighted graph the sums A_t, B_t are real: a configuration is then
// their quantisation, round(A_t / q₃), round(B_t / q₂) (WeightQuanta), and
// `means` holds the mean of the real sums over its sites, which the
// equations use.
struct ConfigurationCounts {
  std::vector<std::vector<std::int32_t>> configs;
  std::vector<std::size_t> counts;  // configs.size() by C
  std::vector<double> means;        // weighted graphs: configs.size() by 2C, else empty
};

// The quanta of a weighted graph's sums: options.weight_quantum times the mean
// positive weight of the 3-site (2-site) cliques (1 where there is none).
struct WeightQuanta {
  double triples = 1.0, pairs = 1.0;
};

double mean_positive(std::span<const double> weights) {
  double sum = 0.0;
  std::size_t count = 0;
  for (double w : weights)
    if (w > 0.0) sum += w, ++count;
  return count == 0 ? 1.0 : sum / static_cast<double>(count);
}

ConfigurationCounts configuration_counts(const SiteGraph& graph, const Labelling& labels, int C,
                                         const WeightQuanta& quanta) {
  const std::size_t K = static_cast<std::size_t>(C);
  const bool weighted = graph.weighted();
  std::unordered_map<std::vector<std::int32_t>, std::uint32_t, detail::ConfigurationHash> ids;
  std::vector<std::vector<std::int32_t>> configs;
  std::vector<std::size_t> counts;
  std::vector<double> sums, real(2 * K);  // weighted: per configuration Σ of its sites' real sums
  std::vector<std::int32_t> key(2 * K), last_key;
  std::uint32_t last = 0;
  bool have_last = false;  // neighbouring sites mostly share a configuration: skip the hash
  for (SiteIndex s = 0; s < graph.size(); ++s) {
    if (graph.degree(s) == 0) continue;
    if (weighted) {
      detail::neighbourhood_sums(graph, labels, C, s, real.data());
      for (std::size_t i = 0; i < 2 * K; ++i)
        key[i] = static_cast<std::int32_t>(std::lround(real[i] / (i < K ? quanta.triples : quanta.pairs)));
    } else {
      detail::neighbourhood_counts(graph, labels, C, s, key.data());
    }
    if (!have_last || key != last_key) {
      const auto [it, inserted] = ids.try_emplace(key, static_cast<std::uint32_t>(configs.size()));
      if (inserted) {
        configs.push_back(key), counts.resize(counts.size() + K, 0);
        if (weighted) sums.resize(sums.size() + 2 * K, 0.0);
      }
      last = it->second, last_key = key, have_last = true;
    }
    ++counts[last * K + labels[s]];
    if (weighted)
      for (std::size_t i = 0; i < 2 * K; ++i) sums[last * 2 * K + i] += real[i];
  }
  // Lexicographic order, so that the equations do not depend on the hash.
  std::vector<std::uint32_t> order(configs.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return configs[x] < configs[y]; });
  ConfigurationCounts out;
  out.configs.reserve(configs.size());
  out.counts.reserve(counts.size());
  for (const std::uint32_t k : order) {
    out.configs.push_back(std::move(configs[k]));
    out.counts.insert(out.counts.end(), counts.begin() + k * K, counts.begin() + (k + 1) * K);
    if (!weighted) continue;
    std::size_t sites = 0;
    for (std::size_t l = 0; l < K; ++l) sites += out.counts[out.counts.size() - K + l];
    for (std::size_t i = 0; i < 2 * K; ++i) out.means.push_back(sums[k * 2 * K + i] / static_cast<double>(sites));
  }
  return out;
}

struct AttemptOptions {
  DerinElliottGrouping grouping;
  std::size_t min_count;
};

struct Attempt {
  std::size_t groups = 0, equations = 0;
  int rank = 0;
  bool determined = false;
  Eigen::VectorXd theta;  // α_2..α_C, β, β₂ (the last two when present)
};

// Builds and solves the system (18) for one grouping and threshold.
Attempt solve_attempt(const ConfigurationCounts& cc, int C, bool has3, bool has2, const AttemptOptions& attempt,
                      double alpha1, const WeightQuanta& quanta) {
  const std::size_t K = static_cast<std::size_t>(C);
  // Unknowns: α_2..α_C, then β (if 3-cliques), then β₂ (if 2-cliques).
  const int n_alpha = C - 1;
  const int col_beta = has3 ? n_alpha : -1;
  const int col_beta2 = has2 ? n_alpha + (has3 ? 1 : 0) : -1;
  const int unknowns = n_alpha + (has3 ? 1 : 0) + (has2 ? 1 : 0);
  std::vector<double> coefficients, rhs;  // the rows of the system, `unknowns` coefficients each
  std::size_t group_count = 0;
  const bool weighted = !cc.means.empty();
  struct Group {
    std::array<std::size_t, 2> count{0, 0};
    std::int32_t d3 = 0, d2 = 0;  // A_l − A_m, B_l − B_m
    double x3 = 0.0, x2 = 0.0;    // weighted: Σ (n_l + n_m) times the real differences
  };
  std::vector<Group> groups;
  std::map<std::pair<std::int32_t, std::int32_t>, Group> by_difference;
  // For a label pair (l, m) the ratio P(l | x_Ns) / P(m | x_Ns) depends on the
  // neighbourhood only through (A_l − A_m, B_l − B_m): grouping by that
  // difference pools every neighbourhood that gives the same equation (17).
  for (int l = 0; l < C; ++l) {
    for (int m = l + 1; m < C; ++m) {
      groups.clear();
      by_difference.clear();
      for (std::size_t k = 0; k < cc.configs.size(); ++k) {
        const std::size_t nl = cc.counts[k * K + l], nm = cc.counts[k * K + m];
        if (nl + nm == 0) continue;
        const std::vector<std::int32_t>& a = cc.configs[k];
        std::int32_t d3 = a[l] - a[m], d2 = a[K + l] - a[K + m];
        double x3 = 0.0, x2 = 0.0;
        if (weighted) {
          // The real differences, and the difference key as their quantisation.
          const double* mean = cc.means.data() + k * 2 * K;
          x3 = mean[l] - mean[m], x2 = mean[K + l] - mean[K + m];
          d3 = static_cast<std::int32_t>(std::lround(x3 / quanta.triples));
          d2 = static_cast<std::int32_t>(std::lround(x2 / quanta.pairs));
        }
        Group& g = attempt.grouping == DerinElliottGrouping::configuration ? groups.emplace_back()
                                                                           : by_difference[{d3, d2}];
        g.d3 = d3, g.d2 = d2;
        g.count[0] += nl, g.count[1] += nm;
        const double sites = static_cast<double>(nl + nm);
        g.x3 += sites * x3, g.x2 += sites * x2;
      }
      for (const auto& [unused, g] : by_difference) groups.push_back(g);
      group_count += groups.size();
      for (const Group& group : groups) {
        const auto& count = group.count;
        if (count[0] < attempt.min_count || count[1] < attempt.min_count) continue;
        // θᵀ [N(m) − N(l)] = ln(n_l / n_m), N(l) = [δ(l), −2 A_l, −2 B_l].
        std::vector<double> row(static_cast<std::size_t>(unknowns), 0.0);
        double b = std::log(static_cast<double>(count[0]) / static_cast<double>(count[1]));
        row[m - 1] += 1.0;
        if (l > 0) row[l - 1] -= 1.0; else b += alpha1;  // α₁ fixed: move it right
        // Weighted: the group's mean real difference.
        const double sites = static_cast<double>(count[0] + count[1]);
        const double x3 = weighted ? group.x3 / sites : static_cast<double>(group.d3);
        const double x2 = weighted ? group.x2 / sites : static_cast<double>(group.d2);
        if (has3) row[col_beta] = 2.0 * x3;
        if (has2) row[col_beta2] = 2.0 * x2;
        coefficients.insert(coefficients.end(), row.begin(), row.end());
        rhs.push_back(b);
      }
    }
  }

  Attempt out;
  out.groups = group_count;
  out.equations = rhs.size();
  if (rhs.empty() || unknowns == 0) return out;
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const auto equations = static_cast<Eigen::Index>(rhs.size());
  const Eigen::MatrixXd A = Eigen::Map<const RowMajor>(coefficients.data(), equations, unknowns);
  const Eigen::VectorXd bvec = Eigen::Map<const Eigen::VectorXd>(rhs.data(), equations);
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(A);
  out.theta = cod.solve(bvec);
  out.rank = static_cast<int>(cod.rank());
  out.determined = out.rank == unknowns && out.theta.allFinite();
  return out;
}

}  // namespace

PriorEstimate estimate_prior(const SiteGraph& graph, const Labelling& labels, int C,
                             const DerinElliottOptions& options) {
  check_labelling_size(labels, graph.size());
  label_counts(labels, C);
  const bool has3 = !graph.triples().empty(), has2 = !graph.pairs().empty();
  if (!(options.weight_quantum > 0.0) || !std::isfinite(options.weight_quantum))
    throw Error("Derin-Elliott: weight quantum must be > 0");
  WeightQuanta quanta;
  if (graph.weighted())
    quanta = {options.weight_quantum * mean_positive(graph.triple_weights()),
              options.weight_quantum * mean_positive(graph.pair_weights())};
  const ConfigurationCounts counts = configuration_counts(graph, labels, C, quanta);
  const int unknowns = C - 1 + (has3 ? 1 : 0) + (has2 ? 1 : 0);

  PriorEstimate est;
  est.alpha.assign(static_cast<std::size_t>(C), options.alpha1);
  est.beta = has3 ? options.fallback_beta : 0.0;
  est.beta2 = has2 && !has3 ? options.fallback_beta : 0.0;
  if (unknowns == 0) return est;  // C = 1 and no clique

  // Relaxation ladder: the requested grouping and threshold first; if that
  // leaves a parameter undetermined, pool by difference, then keep every
  // histogram with both counts non-zero.
  std::vector<AttemptOptions> ladder = {{options.grouping, options.min_count},
                                        {DerinElliottGrouping::difference, options.min_count},
                                        {DerinElliottGrouping::difference, 1}};
  for (std::size_t i = 0; i < ladder.size(); ++i) {
    if (i > 0 && ladder[i].grouping == ladder[i - 1].grouping && ladder[i].min_count == ladder[i - 1].min_count)
      continue;
    const Attempt at = solve_attempt(counts, C, has3, has2, ladder[i], options.alpha1, quanta);
    est.groups = at.groups;
    est.equations = at.equations;
    est.grouping = ladder[i].grouping;
    est.min_count = ladder[i].min_count;
    if (!at.determined) continue;
    for (int l = 1; l < C; ++l) est.alpha[l] = at.theta[l - 1];
    if (has3) est.beta = at.theta[C - 1];
    if (has2) est.beta2 = at.theta[C - 1 + (has3 ? 1 : 0)];
    if (i > 0)
      est.warnings.push_back(std::string("Derin-Elliott: too few equations with configuration counts >= ") +
                             std::to_string(options.min_count) + "; used " + std::to_string(at.equations) +
                             " equations grouped by agreement difference with counts >= " +
                             std::to_string(ladder[i].min_count));
    return est;
  }
  est.fallback = true;
  est.warnings.push_back("Derin-Elliott: the label field gives no usable set of equations (" +
                         std::to_string(est.equations) + " equations for " + std::to_string(unknowns) +
                         " parameters); using alpha = " + std::to_string(options.alpha1) +
                         " for every label and beta = " + std::to_string(options.fallback_beta));
  return est;
}

}  // namespace mrf
