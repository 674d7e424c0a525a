// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/select_labels.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <numeric>
#include <string>

#include <mrf/error.hpp>
#include <mrf/kmeans.hpp>
#include <mrf/mixture.hpp>

#include "renumbered_run.hpp"

namespace mrf {

namespace {

struct ObservationFit {
  double log_likelihood = 0.0;
  int parameters = 0;
};

// The autoregression of a site on its same-label neighbours, r_s = (y_s − μ_l) −
// ρ (m_s − μ_l), l = x_s: m_s the mean of y over the neighbours of s labelled l
// (μ_l if there is none), ρ ∈ [0, 1] the least-squares slope of y_s − μ_l on
// m_s − μ_l over all sites, or 0. The residuals of each label follow the ML
// Gaussian (full covariance, plus the floor) or the ML product of Laplace laws (per
// coordinate median and mean absolute deviation, plus √floor times the root mean
// square), whichever has the larger ln-likelihood − ½ k ln n; of ρ = 0 and the
// fitted ρ (one parameter more), likewise. g: the labels' Gaussians of y.
// Returns Σ_s ln p(r_s) and the parameters of the models kept.
ObservationFit observation_pseudo_likelihood(const SiteGraph& graph, const Eigen::MatrixXd& y, const Labelling& x,
                                             const std::vector<Gaussian>& g, const GaussianOptions& gaussian) {
  const std::size_t n = graph.size();
  const Eigen::Index d = y.cols();
  const std::size_t C = g.size();
  Eigen::MatrixXd dev(static_cast<Eigen::Index>(n), d), nb(static_cast<Eigen::Index>(n), d);  // y − μ, m − μ
  std::vector<double> cross(C, 0.0), square(C, 0.0);
  for (std::size_t s = 0; s < n; ++s) {
    const Eigen::Index i = static_cast<Eigen::Index>(s);
    const Label l = x[s];
    dev.row(i) = y.row(i) - g[l].mean.transpose();
    nb.row(i).setZero();
    std::size_t same = 0;
    for (SiteIndex t : graph.neighbours(static_cast<SiteIndex>(s)))
      if (x[t] == l) nb.row(i) += y.row(static_cast<Eigen::Index>(t)), ++same;
    if (same > 0) nb.row(i) = nb.row(i) / static_cast<double>(same) - g[l].mean.transpose();
    cross[l] += dev.row(i).dot(nb.row(i));
    square[l] += nb.row(i).squaredNorm();
  }
  const double cross_sum = std::accumulate(cross.begin(), cross.end(), 0.0);
  const double square_sum = std::accumulate(square.begin(), square.end(), 0.0);
  const double rho = square_sum > 0.0 ? std::clamp(cross_sum / square_sum, 0.0, 1.0) : 0.0;
  const Eigen::MatrixXd ar = dev - rho * nb;

  // Per label, the ln-likelihood of the residuals r under its Gaussian (ln densities
  // given) and its Laplace product with scales floored at b_min.
  const auto fit = [&](const Eigen::MatrixXd& r, const Eigen::MatrixXd& logd, double b_min, std::vector<double>& normal,
                       std::vector<double>& laplace) {
    normal.assign(C, 0.0), laplace.assign(C, 0.0);
    for (std::size_t s = 0; s < n; ++s) normal[x[s]] += logd(static_cast<Eigen::Index>(s), x[s]);
    std::vector<std::vector<double>> members(C);
    for (Eigen::Index j = 0; j < d; ++j) {
      for (auto& m : members) m.clear();
      for (std::size_t s = 0; s < n; ++s) members[x[s]].push_back(r(static_cast<Eigen::Index>(s), j));
      for (std::size_t l = 0; l < C; ++l) {
        std::vector<double>& v = members[l];
        const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
        std::nth_element(v.begin(), mid, v.end());
        double spread = 0.0;
        for (double e : v) spread += std::abs(e - *mid);
        const double b = spread / static_cast<double>(v.size()) + b_min;
        laplace[l] -= static_cast<double>(v.size()) * std::log(2.0 * b) + spread / b;
      }
    }
  };
  // The floors of estimate_gaussians, relative to what each law describes: for ρ = 0
  // the observations themselves (the Gaussians are icl's), for ρ̂ the residuals.
  const auto scale = [](const Eigen::MatrixXd& m) {  // √ of the mean per-column variance (1 if 0)
    const double v = (m.rowwise() - m.colwise().mean()).squaredNorm() / static_cast<double>(m.size());
    return v > 0.0 ? std::sqrt(v) : 1.0;
  };
  const double root_floor = std::sqrt(gaussian.variance_floor);
  std::vector<double> normal0, laplace0, normal1, laplace1;
  std::vector<std::string> ignored;  // every label is used
  fit(dev, gaussian_log_densities(y, g), root_floor * scale(y), normal0, laplace0);
  fit(ar, gaussian_log_densities(ar, estimate_gaussians(ar, x, static_cast<int>(C), gaussian, ignored)),
      root_floor * scale(ar), normal1, laplace1);
  const int k_normal = static_cast<int>(d + d * (d + 1) / 2), k_laplace = static_cast<int>(2 * d);
  const double half_ln_n = 0.5 * std::log(static_cast<double>(n));
  // Per label the law of larger ln-likelihood − ½ k ln n; then ρ = 0 or ρ̂, likewise.
  const auto laws = [&](const std::vector<double>& normal, const std::vector<double>& laplace, int extra) {
    ObservationFit f;
    f.parameters = extra;
    for (std::size_t l = 0; l < C; ++l) {
      const bool gaussian_law = normal[l] - k_normal * half_ln_n >= laplace[l] - k_laplace * half_ln_n;
      f.log_likelihood += gaussian_law ? normal[l] : laplace[l];
      f.parameters += gaussian_law ? k_normal : k_laplace;
    }
    return f;
  };
  const ObservationFit independent = laws(normal0, laplace0, 0), autoregressive = laws(normal1, laplace1, 1);
  const ObservationFit out =
      independent.log_likelihood - independent.parameters * half_ln_n >=
              autoregressive.log_likelihood - autoregressive.parameters * half_ln_n
          ? independent
          : autoregressive;
  return out;
}

}  // namespace

LabelScore score_labelling(const SiteGraph& graph, const Eigen::MatrixXd& y, const Labelling& labels, int C,
                           LabelCriterion criterion, const GaussianOptions& gaussian) {
  const std::size_t n = graph.size();
  if (labels.size() != n || static_cast<std::size_t>(y.rows()) != n)
    throw Error("score: " + std::to_string(labels.size()) + " labels and " + std::to_string(y.rows()) +
                " observations for " + std::to_string(n) + " sites");
  if (C < 1 || C > max_labels) throw Error("score: number of labels must be in [1, 255], got " + std::to_string(C));
  const std::vector<std::size_t> counts = label_counts(labels, C);
  LabelScore sc;
  sc.labels = C;
  // The labels in use, numbered compactly: an empty label has no parameter.
  std::vector<Label> compact(static_cast<std::size_t>(C), 0);
  for (int l = 0; l < C; ++l)
    if (counts[l] > 0) compact[l] = static_cast<Label>(sc.labels_used++);
  Labelling x(n);
  for (std::size_t s = 0; s < n; ++s) x[s] = compact[labels[s]];
  const int Cu = sc.labels_used;

  std::vector<std::string> ignored;  // no empty label left
  const std::vector<Gaussian> g = estimate_gaussians(y, x, Cu, gaussian, ignored);  // μ_l: their means
  const Eigen::MatrixXd logd = gaussian_log_densities(y, g);
  for (std::size_t s = 0; s < n; ++s) sc.log_likelihood += logd(static_cast<Eigen::Index>(s), x[s]);
  ObservationFit ar;
  if (criterion == LabelCriterion::pl) ar = observation_pseudo_likelihood(graph, y, x, g, gaussian);
  sc.log_observation_pseudo_likelihood = ar.log_likelihood;
  // ln PL at its maximum for this labelling (α, β, β₂ by MPL): how well an MRF
  // prior of this form explains the label field, whatever α, β labelled it.
  if (Cu > 1) sc.log_pseudo_likelihood = estimate_prior_mpl(graph, x, Cu).log_pseudo_likelihood;

  const int d = static_cast<int>(y.cols());
  // Per label: mean and covariance (pl: ρ and its residuals' law instead).
  sc.parameters = (criterion == LabelCriterion::pl ? ar.parameters : sc.labels_used * (d + d * (d + 1) / 2)) +
                  (sc.labels_used - 1) + (graph.triples().empty() ? 0 : 1) + (graph.pairs().empty() ? 0 : 1);
  double ll = 0.0;
  switch (criterion) {
    case LabelCriterion::bic: ll = sc.log_likelihood; break;
    case LabelCriterion::icl: ll = sc.log_likelihood + sc.log_pseudo_likelihood; break;
    case LabelCriterion::pl: ll = sc.log_observation_pseudo_likelihood + sc.log_pseudo_likelihood; break;
  }
  sc.score = -2.0 * ll + sc.parameters * std::log(static_cast<double>(n));
  return sc;
}


SelectLabelsResult select_labels(const SiteGraph& graph, const Eigen::MatrixXd& y, const LabelOptions& options,
                                 const SelectLabelsOptions& sel) {
  if (sel.min_labels < 1 || sel.max_labels > max_labels || sel.min_labels > sel.max_labels)
    throw Error("label range " + std::to_string(sel.min_labels) + ":" + std::to_string(sel.max_labels) +
                " must satisfy 1 <= A <= B <= " + std::to_string(max_labels));
  if (options.estimation.alpha) throw Error("a fixed alpha cannot be combined with an automatic number of labels");
  // Renumbered once for every candidate (rows that do not fit the graph are
  // left to label()'s message).
  if (static_cast<std::size_t>(y.rows()) == graph.size())
    if (const auto order = detail::run_order(graph, options.site_order))
      return detail::run_renumbered(
          graph, y, options, *order,
          [&sel](const SiteGraph& g, const Eigen::MatrixXd& rows, const LabelOptions& inner) {
            return select_labels(g, rows, inner, sel);
          },
          [](SelectLabelsResult& out) -> LabelResult& { return out.result; });
  const std::size_t usable =
      std::min<std::size_t>(graph.size(), count_distinct_rows(y, static_cast<std::size_t>(sel.max_labels)));
  if (static_cast<std::size_t>(sel.min_labels) > usable)
    throw Error("label range " + std::to_string(sel.min_labels) + ":" + std::to_string(sel.max_labels) +
                ": the observations allow at most " + std::to_string(usable) + " labels");
  const int top = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(sel.max_labels), usable));

  SelectLabelsResult out;
  if (top < sel.max_labels)
    out.warnings.push_back("labels " + std::to_string(top + 1) + " to " + std::to_string(sel.max_labels) +
                           " not tried: only " + std::to_string(usable) + " sites or distinct observations");
  double best = 0.0;
  bool chosen_complete = false;
  std::vector<std::string> empty;  // per scored C: its empty labels, if any
  std::exception_ptr first_error;
  // The candidates are MAP labellings, scored as such; certify and the
  // posterior marginals run once, for the chosen C (a rerun of label with the
  // same options and seed, which makes the same MAP labelling).
  const bool finish = options.certify || options.confidence || options.decision != Decision::map;
  for (int C = sel.min_labels; C <= top; ++C) {
    LabelOptions o = options;
    o.labels = C;
    if (finish) {
      o.certify = o.confidence = false;
      o.decision = Decision::map;
    }
    LabelResult r;
    try {
      r = label(graph, y, o);
    } catch (const Error& e) {  // a C the data do not allow: the others may still
      if (!first_error) first_error = std::current_exception();
      out.warnings.push_back("labels " + std::to_string(C) + " skipped: " + e.what());
      continue;
    }
    const LabelScore sc = score_labelling(graph, y, r.labels, C, sel.criterion, o.estimation.gaussian);
    out.scores.push_back(sc);
    empty.push_back(empty_labels(label_counts(r.labels, C)));
    if (sel.on_candidate) sel.on_candidate(C, sc.score);
    // A labelling that leaves labels empty is a labelling with fewer labels,
    // already scored at its own C: it competes only if no C uses all its labels.
    const bool complete = sc.labels_used == C;
    if (out.chosen == 0 || (complete && (!chosen_complete || sc.score < best)) ||
        (!complete && !chosen_complete && sc.score < best)) {
      best = sc.score;
      out.chosen = C;
      chosen_complete = complete;
      out.result = std::move(r);
    }
  }
  if (out.scores.empty()) std::rethrow_exception(first_error);  // no C of the range could be labelled
  if (finish) {
    LabelOptions o = options;
    o.labels = out.chosen;
    out.result = label(graph, y, o);
  }
  if (chosen_complete) {
    for (std::size_t i = 0; i < out.scores.size(); ++i) out.scores[i].excluded = empty[i];
  } else {
    out.warnings.push_back("no C of the range used all its labels; chose the best score regardless");
  }
  return out;
}

}  // namespace mrf
