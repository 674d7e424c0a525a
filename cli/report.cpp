// SPDX-License-Identifier: GPL-3.0-or-later
#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>

#include <mrf/detail/parallel.hpp>
#include <mrf/text_io.hpp>

namespace meshmrf_cli {
namespace {

// The decision, the sampler of the marginals and the confidence summary
// (null entries when nothing was sampled).
nlohmann::json decision_json(const mrf::LabelResult& r, const mrf::LabelOptions& o) {
  using nlohmann::json;
  const bool sampled = !r.confidence.empty();
  json out{{"method", std::string(mrf::to_string(r.decision))},
           {"map_energy", r.map_energy},
           // With --certify: the MAP labelling's own gap to the bound (energy.gap is that of the labelling returned).
           {"map_gap", r.lower_bound ? json((r.map_energy - *r.lower_bound) / std::max(std::abs(r.map_energy), 1e-300))
                                     : json(nullptr)},
           {"changed_sites", sampled && r.decision == mrf::Decision::mpm ? json(r.mpm_changes) : json(nullptr)},
           {"sampler", nullptr},
           {"confidence", nullptr}};
  if (!sampled) return out;
  out["sampler"] = {{"burn_in", o.marginals.burn_in},
                    {"samples", o.marginals.samples},
                    {"sweeps", r.marginals.sweeps},
                    {"samples_counted", r.marginals.samples},
                    {"beta", r.marginal_beta},
                    {"beta2", r.marginal_beta2}};
  double sum = 0.0;
  std::size_t sure = 0;
  for (const double c : r.confidence) sum += c, sure += c >= 0.9;
  const double n = static_cast<double>(r.confidence.size());
  out["confidence"] = {{"mean", sum / n}, {"fraction_at_least_0_9", static_cast<double>(sure) / n}};
  return out;
}

}  // namespace

nlohmann::json make_report(const ReportInput& in) {
  using nlohmann::json;
  const mrf::LabelResult& r = *in.result;
  const mrf::LabelOptions& o = *in.options;
  json mean = json::array(), covariance = json::array();
  for (const mrf::Gaussian& g : r.model.gaussians) {
    mean.push_back(std::vector<double>(g.mean.data(), g.mean.data() + g.mean.size()));
    json rows = json::array();
    for (Eigen::Index i = 0; i < g.covariance.rows(); ++i) {
      std::vector<double> row(static_cast<std::size_t>(g.covariance.cols()));
      for (Eigen::Index j = 0; j < g.covariance.cols(); ++j) row[j] = g.covariance(i, j);
      rows.push_back(row);
    }
    covariance.push_back(rows);
  }
  std::vector<std::string> warnings = in.warnings;
  warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
  json seconds = {{"kmeans", r.seconds.kmeans},
                  {"filter", r.seconds.filter},
                  {"estimate", r.seconds.estimate},
                  {"anneal", r.seconds.anneal}};
  if (o.certify) seconds["certify"] = r.seconds.certify;
  if (r.site_order != mrf::SiteOrder::input) seconds["order"] = r.seconds.order;
  if (!r.confidence.empty()) seconds["marginals"] = r.seconds.marginals;
  if (r.estimation == mrf::Estimation::em) seconds["mixture"] = r.seconds.mixture;
  json selection = nullptr;
  if (in.selection && in.selection_options) {
    json scores = json::array();
    for (const mrf::LabelScore& sc : in.selection->scores)
      scores.push_back({{"labels", sc.labels},
                        {"labels_used", sc.labels_used},
                        {"score", sc.score},
                        {"log_likelihood", sc.log_likelihood},
                        {"log_pseudo_likelihood", sc.log_pseudo_likelihood},
                        {"log_observation_pseudo_likelihood", sc.log_observation_pseudo_likelihood},
                        {"parameters", sc.parameters},
                        {"excluded", sc.excluded.empty() ? json(nullptr) : json(sc.excluded)}});
    selection = {{"criterion", std::string(mrf::to_string(in.selection_options->criterion))},
                 {"range", {in.selection_options->min_labels, in.selection_options->max_labels}},
                 {"chosen", in.selection->chosen},
                 {"scores", scores}};
    warnings.insert(warnings.end(), in.selection->warnings.begin(), in.selection->warnings.end());
  }
  for (const auto& [k, v] : in.seconds) seconds[k] = v;
  json report{
      {"meshmrf_version", MESHMRF_VERSION},
      {"input", {{"mesh", in.input_path}, {"sites", in.sites}, {"site_kind", in.site_kind}}},
      {"attribute",
       {{"spec", in.attribute}, {"dimension", in.attribute_dimension}, {"settings", in.attribute_settings}}},
      {"labels", o.labels},
      {"seed", in.seed},
      {"observation_energy", std::string(mrf::to_string(o.observation))},
      {"parameters",
       {{"alpha", r.model.alpha},
        {"beta", r.model.beta},
        {"beta2", r.model.beta2},
        {"mean", mean},
        {"covariance", covariance}}},
      {"estimation",
       {{"method", std::string(mrf::to_string(r.prior.method))},
        {"strategy", std::string(mrf::to_string(r.estimation))},
        {"strategy_requested", std::string(mrf::to_string(o.estimation.strategy))},
        {"iterations", r.estimation_iterations},
        {"prior_reestimations", r.prior_reestimations},
        {"pseudo_likelihood_fallbacks", r.pseudo_likelihood_fallbacks},
        {"pseudo_likelihood_iterations", r.prior.iterations},
        {"mixture",
         r.estimation == mrf::Estimation::em
             ? json{{"iterations", r.mixture_iterations},
                    {"converged", r.mixture_converged},
                    {"log_likelihood", r.mixture_log_likelihood},
                    {"weights", r.mixture_weights}}
             : json(nullptr)},
        {"groups", r.prior.groups},
        {"grouping", std::string(mrf::to_string(r.prior.grouping))},
        {"min_count_used", r.prior.min_count},
        {"equations", r.prior.equations},
        {"fallback", r.prior.fallback},
        {"min_count", o.estimation.derin_elliott.min_count},
        {"beta_given", o.estimation.beta.has_value()},
        {"beta2_given", o.estimation.beta2.has_value()},
        {"filter_passes", o.filter_passes},
        {"smoothing_passes", r.smoothing_passes},
        {"kmeans",
         {{"restarts", r.kmeans_restarts},
          {"chosen_restart", r.kmeans_restart},
          {"sum_of_squares", r.kmeans_sum_of_squares}}},
        {"beta_scale", r.beta_scale}}},
      {"label_selection", selection},
      {"optimizer", std::string(mrf::to_string(r.optimizer))},
      {"optimizer_requested", std::string(mrf::to_string(o.optimizer.method))},
      {"site_order", std::string(mrf::to_string(r.site_order))},
      {"polish", r.polished},
      {"preset", in.preset},
      {"anneal",
       {{"t1", o.optimizer.schedule.t1},
        {"cooling", o.optimizer.schedule.cooling},
        {"iterations", o.optimizer.schedule.iterations},
        // As used: 0 (all cores) resolved, at most one per site.
        {"threads", mrf::detail::worker_count(o.optimizer.schedule.threads, in.sites)},
        {"sweeps", static_cast<int>(r.trace.size())}}},
      {"energy",
       {{"kmeans", r.kmeans_energy},
        {"start", r.start_energy},
        {"kept_start", r.kept_start.empty() ? json(nullptr) : json(r.kept_start)},
        {"final", r.final_energy},
        {"trace", r.trace},
        {"optimum", r.optimum ? json(*r.optimum) : json(nullptr)},
        {"gap", r.gap ? json(*r.gap) : json(nullptr)},
        {"lower_bound", r.lower_bound ? json(*r.lower_bound) : json(nullptr)},
        {"gap_per_site", r.gap_per_site ? json(*r.gap_per_site) : json(nullptr)},
        {"certify_energy", r.certify_energy ? json(*r.certify_energy) : json(nullptr)}}},
      {"label_counts", r.label_counts},
      {"skipped", {{"faces", in.skipped_faces}, {"edges", in.skipped_edges}}},
      {"regions", in.regions},
      {"seconds", seconds},
      {"warnings", warnings},
  };
  if (!in.clique_weights.is_null()) report["clique_weights"] = in.clique_weights;
  report["decision"] = decision_json(r, o);
  return report;
}

void write_report(const std::string& path, const nlohmann::json& report) {
  const std::string text = report.dump(2) + "\n";
  mrf::write_file_atomically(path, [&](std::ostream& os) { os << text; }, false);
}

}  // namespace meshmrf_cli
