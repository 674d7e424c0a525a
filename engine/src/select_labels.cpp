// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/select_labels.hpp>

#include <cmath>
#include <exception>
#include <string>

#include <mrf/error.hpp>
#include <mrf/kmeans.hpp>
#include <mrf/mixture.hpp>

namespace mrf {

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
  const Eigen::MatrixXd logd = gaussian_log_densities(y, estimate_gaussians(y, x, Cu, gaussian, ignored));
  for (std::size_t s = 0; s < n; ++s) sc.log_likelihood += logd(static_cast<Eigen::Index>(s), x[s]);
  // ln PL at its maximum for this labelling (α, β, β₂ by MPL): how well an MRF
  // prior of this form explains the label field, whatever α, β labelled it.
  if (Cu > 1) sc.log_pseudo_likelihood = estimate_prior_mpl(graph, x, Cu).log_pseudo_likelihood;

  const int d = static_cast<int>(y.cols());
  sc.parameters = sc.labels_used * d + sc.labels_used * d * (d + 1) / 2 + (sc.labels_used - 1) +
                  (graph.triples().empty() ? 0 : 1) + (graph.pairs().empty() ? 0 : 1);
  const double ll = sc.log_likelihood + (criterion == LabelCriterion::icl ? sc.log_pseudo_likelihood : 0.0);
  sc.score = -2.0 * ll + sc.parameters * std::log(static_cast<double>(n));
  return sc;
}


SelectLabelsResult select_labels(const SiteGraph& graph, const Eigen::MatrixXd& y, const LabelOptions& options,
                                 const SelectLabelsOptions& sel) {
  if (sel.min_labels < 1 || sel.max_labels > max_labels || sel.min_labels > sel.max_labels)
    throw Error("label range " + std::to_string(sel.min_labels) + ":" + std::to_string(sel.max_labels) +
                " must satisfy 1 <= A <= B <= " + std::to_string(max_labels));
  if (options.estimation.alpha) throw Error("a fixed alpha cannot be combined with an automatic number of labels");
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
  for (int C = sel.min_labels; C <= top; ++C) {
    LabelOptions o = options;
    o.labels = C;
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
  if (chosen_complete) {
    for (std::size_t i = 0; i < out.scores.size(); ++i) out.scores[i].excluded = empty[i];
  } else {
    out.warnings.push_back("no C of the range used all its labels; chose the best score regardless");
  }
  return out;
}

}  // namespace mrf
