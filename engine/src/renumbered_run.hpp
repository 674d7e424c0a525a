// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// label() and select_labels() on renumbered sites (LabelOptions::site_order).

#include <chrono>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include <mrf/label.hpp>
#include <mrf/site_order.hpp>

namespace mrf::detail {

/// The order to run in: nothing for the input's order.
std::optional<std::vector<SiteIndex>> run_order(const SiteGraph& graph, SiteOrder order);

/// Puts every per-site array of r (labels, k-means and filtered labels,
/// marginals, confidence) back in the input's order; entry i of each belongs
/// to input site order[i].
void restore_input_order(std::span<const SiteIndex> order, LabelResult& r);

/// run(graph', y', options') on the graph renumbered by `order`, its
/// observations' rows in that order and options.site_order = input; its
/// LabelResult `result_of(out)` back in the input's order, with the time of
/// both renumberings.
template <class Run, class ResultOf>
auto run_renumbered(const SiteGraph& graph, const Eigen::MatrixXd& y, const LabelOptions& options,
                    const std::vector<SiteIndex>& order, Run run, ResultOf result_of) {
  const auto start = std::chrono::steady_clock::now();
  if (options.on_stage) options.on_stage("order");
  const SiteGraph renumbered = permute_sites(graph, order, options.optimizer.schedule.threads);
  const Eigen::MatrixXd rows = y(order, Eigen::all);
  LabelOptions inner = options;
  inner.site_order = SiteOrder::input;
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  auto out = run(renumbered, rows, inner);
  const auto back = std::chrono::steady_clock::now();
  LabelResult& r = result_of(out);
  restore_input_order(order, r);
  r.site_order = SiteOrder::breadth_first;
  r.seconds.order = seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - back).count();
  return out;
}

}  // namespace mrf::detail
