// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/estimate.hpp>

#include <algorithm>
#include <optional>
#include <cmath>
#include <array>
#include <map>
#include <numeric>
#include <unordered_map>
#include <utility>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include <mrf/error.hpp>


namespace mrf {

std::string_view to_string(PriorMethod m) {
  return m == PriorMethod::derin_elliott ? "derin-elliott" : "pseudo-likelihood";
}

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
  if (d == 1) {  // the usual scalar attribute, on plain arrays: same sums, no per-row expressions
    std::vector<double> sum(static_cast<std::size_t>(C), 0.0), sq(static_cast<std::size_t>(C), 0.0);
    const double* v = y.data();
    for (Eigen::Index i = 0; i < n; ++i) sum[labels[i]] += v[i];
    for (int l = 0; l < C; ++l)
      if (counts[l] > 0) out[l].mean[0] = sum[l] / static_cast<double>(counts[l]);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double r = v[i] - out[labels[i]].mean[0];
      sq[labels[i]] += r * r;
    }
    for (int l = 0; l < C; ++l) out[l].covariance(0, 0) = sq[l];
  } else {
    for (Eigen::Index i = 0; i < n; ++i) out[labels[i]].mean += y.row(i).transpose();
    for (int l = 0; l < C; ++l)
      if (counts[l] > 0) out[l].mean /= static_cast<double>(counts[l]);
    Eigen::VectorXd r(d);
    for (Eigen::Index i = 0; i < n; ++i) {
      r.noalias() = y.row(i).transpose() - out[labels[i]].mean;
      out[labels[i]].covariance.noalias() += r * r.transpose();
    }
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

namespace {

// Per site s (row of 2C): A_t, then B_t, for every label t.
std::vector<std::int32_t> agreement_counts(const SiteGraph& graph, const Labelling& labels, int C) {
  std::vector<std::int32_t> agree(graph.size() * 2 * static_cast<std::size_t>(C), 0);
  for (SiteIndex s = 0; s < graph.size(); ++s) {
    std::int32_t* a = &agree[static_cast<std::size_t>(s) * 2 * C];
    const auto neighbours = graph.neighbours(s);
    const auto cliques = graph.cliques_with(s);
    for (std::size_t k = 0; k < neighbours.size(); ++k) {
      const Label t = labels[neighbours[k]];
      a[t] += cliques[k].triples;
      a[C + t] += cliques[k].pairs;
    }
  }
  return agree;
}

struct ConfigHash {
  std::size_t operator()(const std::vector<std::int32_t>& v) const {
    std::uint64_t h = 1469598103934665603ULL;
    for (std::int32_t x : v) h = (h ^ static_cast<std::uint32_t>(x)) * 1099511628211ULL;
    return static_cast<std::size_t>(h);
  }
};

// The distinct neighbourhood configurations (A_1..A_C, B_1..B_C) of the sites
// with neighbours, in lexicographic order, and per configuration the number of
// sites of each label: everything the equations (17) need, gathered in one
// pass over the sites, so each attempt and label pair costs a pass over the
// configurations (a few hundred) instead of one over the sites.
struct ConfigurationCounts {
  std::vector<std::vector<std::int32_t>> configs;
  std::vector<std::size_t> counts;  // configs.size() by C
};

// The configurations in lexicographic order, each with its row of counts.
ConfigurationCounts sorted_configurations(std::vector<std::vector<std::int32_t>> configs,
                                          const std::vector<std::size_t>& counts, std::size_t K) {
  std::vector<std::uint32_t> order(configs.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return configs[x] < configs[y]; });
  ConfigurationCounts out;
  out.configs.reserve(configs.size());
  out.counts.reserve(counts.size());
  for (const std::uint32_t k : order) {
    out.configs.push_back(std::move(configs[k]));
    out.counts.insert(out.counts.end(), counts.begin() + k * K, counts.begin() + (k + 1) * K);
  }
  return out;
}

// configuration_counts for C ≤ 4 when no site's clique counts sum past 65535:
// A_t and B_t are 16-bit fields of two words, hashed and compared as two
// integers instead of a vector of 2C (a fifth of Derin–Elliott's time at 8K
// sites). Returns nothing when the counts do not fit.
std::optional<ConfigurationCounts> packed_configuration_counts(const SiteGraph& graph, const Labelling& labels,
                                                               int C) {
  if (C > 4 || graph.max_clique_sums().triples > 0xffff || graph.max_clique_sums().pairs > 0xffff)
    return std::nullopt;
  struct Key {
    std::uint64_t a = 0, b = 0;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      return static_cast<std::size_t>((k.a * 0x9e3779b97f4a7c15ULL) ^ (k.b * 0xc2b2ae3d27d4eb4fULL) ^ (k.a >> 31));
    }
  };
  const SiteIndex* rowstart = graph.neighbour_offsets().data();
  const SiteIndex* column = graph.neighbour_sites().data();
  const NeighbourCliques* cliques = graph.neighbour_cliques().data();
  const std::size_t K = static_cast<std::size_t>(C);
  std::unordered_map<Key, std::uint32_t, KeyHash> ids;
  std::vector<Key> keys;
  std::vector<std::size_t> counts;
  Key last;
  std::uint32_t last_id = 0;
  bool have_last = false;  // neighbouring sites mostly share a configuration: skip the hash
  for (std::size_t s = 0; s < graph.size(); ++s) {
    if (rowstart[s] == rowstart[s + 1]) continue;
    Key k;
    for (SiteIndex e = rowstart[s]; e < rowstart[s + 1]; ++e) {
      const unsigned shift = unsigned{labels[column[e]]} << 4;
      k.a += std::uint64_t{cliques[e].triples} << shift;
      k.b += std::uint64_t{cliques[e].pairs} << shift;
    }
    if (!have_last || !(k == last)) {
      const auto [it, inserted] = ids.try_emplace(k, static_cast<std::uint32_t>(keys.size()));
      if (inserted) keys.push_back(k), counts.resize(counts.size() + K, 0);
      last = k, last_id = it->second, have_last = true;
    }
    ++counts[last_id * K + labels[s]];
  }
  std::vector<std::vector<std::int32_t>> configs(keys.size(), std::vector<std::int32_t>(2 * K));
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (std::size_t t = 0; t < K; ++t) {
      configs[i][t] = static_cast<std::int32_t>((keys[i].a >> (16 * t)) & 0xffff);
      configs[i][K + t] = static_cast<std::int32_t>((keys[i].b >> (16 * t)) & 0xffff);
    }
  return sorted_configurations(std::move(configs), counts, K);
}

ConfigurationCounts configuration_counts(const SiteGraph& graph, const Labelling& labels, int C) {
  if (auto packed = packed_configuration_counts(graph, labels, C)) return std::move(*packed);
  const std::size_t K = static_cast<std::size_t>(C);
  std::unordered_map<std::vector<std::int32_t>, std::uint32_t, ConfigHash> ids;
  std::vector<std::vector<std::int32_t>> configs;
  std::vector<std::size_t> counts;
  std::vector<std::int32_t> key(2 * K), last_key;
  std::uint32_t last = 0;
  bool have_last = false;  // neighbouring sites mostly share a configuration: skip the hash
  for (SiteIndex s = 0; s < graph.size(); ++s) {
    if (graph.degree(s) == 0) continue;
    std::fill(key.begin(), key.end(), 0);  // A_t, then B_t (no n by 2C table: its pages cost more than this)
    const auto neighbours = graph.neighbours(s);
    const auto cliques = graph.cliques_with(s);
    for (std::size_t k = 0; k < neighbours.size(); ++k) {
      const Label t = labels[neighbours[k]];
      key[t] += cliques[k].triples;
      key[K + t] += cliques[k].pairs;
    }
    if (!have_last || key != last_key) {
      const auto [it, inserted] = ids.try_emplace(key, static_cast<std::uint32_t>(configs.size()));
      if (inserted) configs.push_back(key), counts.resize(counts.size() + K, 0);
      last = it->second, last_key = key, have_last = true;
    }
    ++counts[last * K + labels[s]];
  }
  return sorted_configurations(std::move(configs), counts, K);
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
                      double alpha1) {
  const std::size_t K = static_cast<std::size_t>(C);
  // Unknowns: α_2..α_C, then β (if 3-cliques), then β₂ (if 2-cliques).
  const int n_alpha = C - 1;
  const int col_beta = has3 ? n_alpha : -1;
  const int col_beta2 = has2 ? n_alpha + (has3 ? 1 : 0) : -1;
  const int unknowns = n_alpha + (has3 ? 1 : 0) + (has2 ? 1 : 0);
  std::vector<std::vector<double>> rows;
  std::vector<double> rhs;
  std::size_t group_count = 0;
  struct Group {
    std::array<std::size_t, 2> count{0, 0};
    std::int32_t d3 = 0, d2 = 0;  // A_l − A_m, B_l − B_m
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
        const std::int32_t d3 = a[l] - a[m], d2 = a[K + l] - a[K + m];
        Group& g = attempt.grouping == DerinElliottGrouping::configuration ? groups.emplace_back()
                                                                           : by_difference[{d3, d2}];
        g.d3 = d3, g.d2 = d2;
        g.count[0] += nl, g.count[1] += nm;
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
        if (has3) row[col_beta] = 2.0 * static_cast<double>(group.d3);
        if (has2) row[col_beta2] = 2.0 * static_cast<double>(group.d2);
        rows.push_back(std::move(row));
        rhs.push_back(b);
      }
    }
  }

  Attempt out;
  out.groups = group_count;
  out.equations = rows.size();
  if (rows.empty() || unknowns == 0) return out;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(rows.size()), unknowns);
  Eigen::VectorXd bvec(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (int j = 0; j < unknowns; ++j) A(static_cast<Eigen::Index>(i), j) = rows[i][j];
    bvec[static_cast<Eigen::Index>(i)] = rhs[i];
  }
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(A);
  out.theta = cod.solve(bvec);
  out.rank = static_cast<int>(cod.rank());
  out.determined = out.rank == unknowns && out.theta.allFinite();
  return out;
}

}  // namespace

PriorEstimate estimate_prior(const SiteGraph& graph, const Labelling& labels, int C,
                             const DerinElliottOptions& options) {
  if (labels.size() != graph.size())
    throw Error("labelling has " + std::to_string(labels.size()) + " entries for " + std::to_string(graph.size()) +
                " sites");
  label_counts(labels, C);
  const bool has3 = !graph.triples().empty(), has2 = !graph.pairs().empty();
  const ConfigurationCounts counts = configuration_counts(graph, labels, C);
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
    const Attempt at = solve_attempt(counts, C, has3, has2, ladder[i], options.alpha1);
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

PriorEstimate estimate_prior_mpl(const SiteGraph& graph, const Labelling& labels, int C,
                                 const PseudoLikelihoodOptions& options) {
  if (labels.size() != graph.size())
    throw Error("labelling has " + std::to_string(labels.size()) + " entries for " + std::to_string(graph.size()) +
                " sites");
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
  const std::vector<std::int32_t> agree = agreement_counts(graph, labels, C);
  std::unordered_map<std::vector<std::int32_t>, std::size_t, ConfigHash> pooled;
  std::vector<std::int32_t> key(static_cast<std::size_t>(2 * C + 1));
  for (SiteIndex s = 0; s < graph.size(); ++s) {
    const std::int32_t* a = &agree[static_cast<std::size_t>(s) * 2 * C];
    key[0] = labels[s];
    std::copy(a, a + 2 * C, key.begin() + 1);
    ++pooled[key];
  }
  struct Config {
    int label;
    double weight;
    std::vector<double> a, b;  // 2 A_l, 2 B_l
  };
  std::vector<Config> configs;
  configs.reserve(pooled.size());
  for (const auto& [k, count] : pooled) {
    Config c{k[0], static_cast<double>(count), std::vector<double>(static_cast<std::size_t>(C)),
             std::vector<double>(static_cast<std::size_t>(C))};
    for (int l = 0; l < C; ++l) c.a[l] = 2.0 * k[1 + l], c.b[l] = 2.0 * k[1 + C + l];
    configs.push_back(std::move(c));
  }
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
