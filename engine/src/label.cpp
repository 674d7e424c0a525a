// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/label.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include <mrf/energy.hpp>
#include <mrf/error.hpp>
#include <mrf/marginals.hpp>
#include <mrf/format.hpp>
#include <mrf/random.hpp>
#include <mrf/smooth_observations.hpp>

#include "renumbered_run.hpp"

namespace mrf {

LabelOptions LabelOptions::paper() {
  LabelOptions o;
  o.estimation.strategy = Estimation::paper;
  o.observation = ObservationEnergy::paper;
  o.optimizer.method = Optimizer::anneal;
  o.optimizer.polish = false;
  return o;
}

LabelOptions preset_options(LabelPreset preset) {
  return preset == LabelPreset::paper ? LabelOptions::paper() : LabelOptions{};
}

std::string empty_labels(const std::vector<std::size_t>& counts) {
  std::string list;
  std::size_t empty = 0;
  for (std::size_t l = 0; l < counts.size(); ++l) {
    if (counts[l] > 0 || (l > 0 && counts[l - 1] == 0)) continue;  // a run of empty labels starts at l
    std::size_t end = l;
    while (end + 1 < counts.size() && counts[end + 1] == 0) ++end;
    empty += end - l + 1;
    list += (list.empty() ? "" : ", ") + std::to_string(l) + (end > l ? "-" + std::to_string(end) : "");
  }
  if (empty == 0) return {};
  return std::to_string(empty) + " of " + std::to_string(counts.size()) + (empty == 1 ? " labels is" : " labels are") +
         " empty (" + list + ")";
}

namespace {

class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

void check_options(const SiteGraph& graph, const Eigen::MatrixXd& y, const LabelOptions& o) {
  const std::size_t n = graph.size();
  const int C = o.labels;
  if (static_cast<std::size_t>(y.rows()) != n)
    throw Error("attribute has " + std::to_string(y.rows()) + " rows for " + std::to_string(n) + " sites");
  if (y.cols() < 1) throw Error("attribute has no columns");
  if (C < 1 || C > max_labels)
    throw Error("number of labels must be in [1, " + std::to_string(max_labels) + "], got " + std::to_string(C));
  if (static_cast<std::size_t>(C) > n)
    throw Error("number of labels " + std::to_string(C) + " exceeds the " + std::to_string(n) + " sites");
  const EstimationOptions& e = o.estimation;
  if (e.alpha && static_cast<int>(e.alpha->size()) != C)
    throw Error("alpha has " + std::to_string(e.alpha->size()) + " values for " + std::to_string(C) + " labels");
  if (e.spatial_iterations < 1) throw Error("spatial iterations must be >= 1");
  if (!(e.spatial_beta_scale > 0.0) || !std::isfinite(e.spatial_beta_scale))
    throw Error("spatial beta scale must be > 0");
  if (!(o.certify_tolerance >= 0.0)) throw Error("certify tolerance must be >= 0");
  if (o.smoothing_passes.value_or(0) < 0) throw Error("smoothing passes must be >= 0");
  if (o.marginals.burn_in < 0) throw Error("burn-in sweeps must be >= 0");
  if (o.marginals.samples < 1) throw Error("sample sweeps must be >= 1");
}

// k-means (step 1), on neighbour-averaged observations when smoothing is on.
struct InitialClustering {
  KMeansResult kmeans;
  int smoothing_passes = 0;  // resolved; 0 when the averaged values allow fewer than C labels
  std::vector<std::string> warnings;
};

InitialClustering initial_clustering(const SiteGraph& graph, const Eigen::MatrixXd& y, const LabelOptions& o,
                                     Estimation strategy) {
  const int C = o.labels;
  const KMeansOptions kmeans_options{o.kmeans_iterations, o.seed, o.optimizer.schedule.threads, o.kmeans_restarts};
  InitialClustering out;
  out.smoothing_passes = o.smoothing_passes.value_or(strategy == Estimation::spatial ? 2 : 0);
  if (out.smoothing_passes > 0) {
    // C is still bounded by the distinct raw values (averaging creates new ones).
    if (y.allFinite()) {
      const std::size_t distinct = count_distinct_rows(y, static_cast<std::size_t>(C));
      if (distinct < static_cast<std::size_t>(C))
        throw Error("number of labels " + std::to_string(C) + " exceeds the " + std::to_string(distinct) +
                    " distinct attribute values");
    }
    const Eigen::MatrixXd smooth = smooth_observations(graph, y, out.smoothing_passes);
    // Averaging can also merge values (one pass makes a tetrahedron's four
    // equal): then the raw values, which allow C, are clustered.
    if (count_distinct_rows(smooth, static_cast<std::size_t>(C)) >= static_cast<std::size_t>(C)) {
      out.kmeans = kmeans(smooth, C, kmeans_options);
      return out;
    }
    out.warnings.push_back("neighbour averaging leaves fewer than " + std::to_string(C) +
                           " distinct values; k-means ran on the raw observations");
    out.smoothing_passes = 0;
  }
  out.kmeans = kmeans(y, C, kmeans_options);
  return out;
}

void record_clustering(InitialClustering clustering, LabelResult& r) {
  r.smoothing_passes = clustering.smoothing_passes;
  r.kmeans_labels = std::move(clustering.kmeans.labels);
  r.kmeans_restarts = clustering.kmeans.restarts;
  r.kmeans_restart = clustering.kmeans.restart;
  r.kmeans_sum_of_squares = clustering.kmeans.sum_of_squares;
  r.warnings = std::move(clustering.warnings);
}

void record_mixture(const MixtureResult& mixture, LabelResult& r) {
  r.mixture_iterations = mixture.iterations;
  r.mixture_converged = mixture.converged;
  r.mixture_log_likelihood = mixture.log_likelihood;
  r.mixture_weights = mixture.weights;
  r.warnings.insert(r.warnings.end(), mixture.warnings.begin(), mixture.warnings.end());
}

// Decision mpm or confidence: the posterior marginals of the final model,
// sampled from the MAP labelling r.labels (U = r.final_energy), then the MPM
// labelling in its place for decision mpm, and the confidence of the result.
// With marginal_beta_unscaled, the sampled model has β, β₂ divided by
// r.beta_scale (the estimate before the island bound).
void apply_decision(const SiteGraph& graph, const Eigen::MatrixXd& y, const Energy& energy, const LabelOptions& o,
                    LabelResult& r) {
  MarginalOptions mo = o.marginals;
  mo.seed = mix64(o.seed ^ 0x6d617267696eULL);  // a stream of its own, apart from k-means and annealing
  mo.threads = o.optimizer.schedule.threads;
  r.marginal_beta = r.model.beta, r.marginal_beta2 = r.model.beta2;
  if (o.marginal_beta_unscaled && r.beta_scale != 1.0) {
    Model sampled = r.model;
    sampled.beta = r.marginal_beta = r.model.beta / r.beta_scale;
    sampled.beta2 = r.marginal_beta2 = r.model.beta2 / r.beta_scale;
    r.marginals = estimate_marginals(Energy(graph, sampled, y, mo.threads), r.labels, mo);
  } else {
    r.marginals = estimate_marginals(energy, r.labels, mo);
  }
  if (r.marginals.stopped) r.completed = false;
  if (o.decision == Decision::mpm) {
    Labelling mpm = mpm_labels(r.marginals);
    for (std::size_t s = 0; s < mpm.size(); ++s) r.mpm_changes += mpm[s] != r.labels[s];
    r.labels = std::move(mpm);
    r.final_energy = energy.total(r.labels, mo.threads);
  }
  r.confidence = label_confidence(r.marginals, r.labels);
}

// The MAP labelling (step 4), and for ice (and spatial with
// spatial_iterations > 1) the rounds of re-estimation and relabelling after it.
struct Optimization {
  OptimizeResult result;           // the labelling kept
  OptimizeOptions options;         // that made it, `auto` resolved
  std::unique_ptr<Energy> energy;  // of its model
  Model model;
  PriorEstimate prior;
  int iterations = 1, prior_reestimations = 0, pseudo_likelihood_fallbacks = 0;
  bool cut_fallback = false;  // `auto` met β < 0 and annealed in some round
  std::vector<std::string> warnings;
};

// The energy of `model` and the optimizer options for labelling `round`
// (1-based): `auto` resolved for this model (β may change between ICE rounds;
// cut_fallback is set when it anneals), the seed derived from
// LabelOptions::seed, independent of the k-means stream, and from the round.
std::pair<std::unique_ptr<Energy>, OptimizeOptions> prepare_round(const SiteGraph& graph, const Eigen::MatrixXd& y,
                                                                  const LabelOptions& o, const Model& model,
                                                                  int round, bool& cut_fallback) {
  auto energy = std::make_unique<Energy>(graph, model, y, o.optimizer.schedule.threads);
  OptimizeOptions oo = o.optimizer;
  oo.schedule.seed = mix64(o.seed ^ 0x616e6e65616cULL);
  if (oo.method == Optimizer::automatic) {
    oo = resolve_optimizer(*energy, oo);
    if (oo.method == Optimizer::anneal) cut_fallback = true;
  }
  if (round > 1) oo.schedule.seed = mix64(oo.schedule.seed + static_cast<std::uint64_t>(round));
  return {std::move(energy), oo};
}

// α, β re-estimated from a labelling for ICE: Derin–Elliott, or maximum
// pseudo-likelihood when Derin–Elliott finds no usable set of equations.
PriorEstimate reestimate_prior(const SiteGraph& graph, const Labelling& labels, int C, const EstimationOptions& o,
                               bool& used_mpl) {
  PriorEstimate de = estimate_prior(graph, labels, C, o.derin_elliott);
  used_mpl = de.fallback;
  if (!de.fallback) return de;
  return estimate_prior_mpl(graph, labels, C, o.pseudo_likelihood);
}

Optimization optimize_model(const SiteGraph& graph, const Eigen::MatrixXd& y, const LabelOptions& o,
                            const Labelling& start, EstimatedModel estimated,
                            const std::function<void(std::string_view)>& stage) {
  Optimization out;
  out.model = std::move(estimated.model);
  out.prior = std::move(estimated.report.prior);
  std::tie(out.energy, out.options) = prepare_round(graph, y, o, out.model, 1, out.cut_fallback);
  stage(to_string(out.options.method));  // the optimizer that runs, `auto` resolved
  out.result = optimize(*out.energy, start, out.options);
  return out;
}

// Iterated conditional estimation: every parameter re-estimated from the
// current labelling (caller-given ones kept), then a new labelling from it,
// until (almost) no label changes. spatial: the same on the Gaussians only,
// α and β kept. A round whose labelling empties a label that the current one
// uses is discarded, and the iteration ends (collapse guard).
void iterate_estimation(const SiteGraph& graph, const Eigen::MatrixXd& y, const LabelOptions& o, Estimation strategy,
                        Optimization& cur) {
  const std::size_t n = graph.size();
  const int C = o.labels;
  const bool ice = strategy == Estimation::ice;
  const std::string name = ice ? "ice" : "spatial";
  const EstimationOptions& e = o.estimation;
  const int max_iterations = ice ? e.ice_max_iterations : e.spatial_iterations;
  for (int it = 2; it <= max_iterations; ++it) {
    Model next_model = cur.model;
    std::vector<std::string> gaussian_warnings;
    next_model.gaussians = estimate_gaussians(y, cur.result.labels, C, e.gaussian, gaussian_warnings);
    bool used_mpl = false;
    PriorEstimate prior = cur.prior;
    if (ice && e.ice_reestimate_prior) {
      prior = reestimate_prior(graph, cur.result.labels, C, e, used_mpl);
      ++cur.prior_reestimations;
      cur.pseudo_likelihood_fallbacks += used_mpl;
    }
    next_model.alpha = e.alpha.value_or(prior.alpha);
    next_model.beta = e.beta.value_or(prior.beta);
    next_model.beta2 = e.beta2.value_or(prior.beta2);
    auto [next_energy, next_oo] = prepare_round(graph, y, o, next_model, it, cur.cut_fallback);
    OptimizeResult next = optimize(*next_energy, cur.result.labels, next_oo);
    const std::vector<std::size_t> before = label_counts(cur.result.labels, C), after = label_counts(next.labels, C);
    int vanished = -1;
    for (int l = 0; l < C && vanished < 0; ++l)
      if (before[l] > 0 && after[l] == 0) vanished = l;
    if (vanished >= 0) {
      cur.warnings.push_back(name + ": label " + std::to_string(vanished) + " vanished in labelling " +
                             std::to_string(it) + "; kept labelling " + std::to_string(it - 1) + " and its model");
      break;
    }
    std::size_t changed = 0;
    for (std::size_t s = 0; s < n; ++s) changed += next.labels[s] != cur.result.labels[s];
    cur.result = std::move(next);
    cur.model = std::move(next_model);
    cur.prior = std::move(prior);
    cur.energy = std::move(next_energy);
    cur.options = next_oo;
    cur.iterations = it;
    if (static_cast<double>(changed) <= e.ice_tolerance * static_cast<double>(n)) break;
  }
  if (cur.pseudo_likelihood_fallbacks > 0)
    cur.warnings.push_back("ice: Derin-Elliott found no usable equations on " +
                           std::to_string(cur.pseudo_likelihood_fallbacks) + " of " +
                           std::to_string(cur.prior_reestimations) +
                           " labellings; alpha and beta were estimated by maximum pseudo-likelihood there");
}

// The model, the estimate and the warnings of the labelling kept, in the result.
void record_optimization(const SiteGraph& graph, Optimization& opt, LabelResult& r) {
  r.model = std::move(opt.model);
  r.prior = std::move(opt.prior);
  r.estimation_iterations = opt.iterations;
  r.prior_reestimations = opt.prior_reestimations;
  r.pseudo_likelihood_fallbacks = opt.pseudo_likelihood_fallbacks;
  r.optimizer = opt.options.method;
  r.polished = opt.options.polish && (r.optimizer == Optimizer::anneal || r.optimizer == Optimizer::gibbs);
  r.warnings.insert(r.warnings.end(), opt.warnings.begin(), opt.warnings.end());
  r.warnings.insert(r.warnings.end(), r.prior.warnings.begin(), r.prior.warnings.end());
  if (graph.pairs().empty() && graph.triples().empty() && graph.size() > 1)
    r.warnings.push_back("the site graph has no cliques: there is no spatial prior, and the labelling is the "
                         "per-site classification of the observations");
  if (r.model.beta < 0.0 || r.model.beta2 < 0.0)
    r.warnings.push_back("beta < 0: the prior favours label changes between neighbours");
  if (opt.cut_fallback)
    r.warnings.push_back("beta < 0: minimum cuts cannot represent the model; annealing with a polish instead");
}

// The k-means labels are a start too, and the filter can raise U above
// theirs: the result is the lowest of the optimizer's result, its start (kept
// by optimize) and the k-means labels.
void keep_lowest(Optimization& opt, int threads, LabelResult& r) {
  r.kmeans_energy = opt.energy->total(r.kmeans_labels, threads);
  r.start_energy = opt.result.start_energy;
  if (opt.result.start_kept) r.kept_start = "start";
  if (r.kmeans_energy < opt.result.energy) {
    opt.result.labels = r.kmeans_labels;
    opt.result.energy = r.kmeans_energy;
    r.kept_start = "kmeans";
  }
  if (!r.kept_start.empty())
    r.warnings.push_back("the optimizer reached no labelling below the " +
                         std::string(r.kept_start == "kmeans" ? "k-means labels" : "labels it started from") +
                         "; they are the result");
}

// The certificate: a lower bound on min U, the exact minimum where one cut
// gives it, else a TRW-S bound (the optimizer's own when it ran trws), stopped
// once it certifies the MAP labelling's result.energy within certify_tolerance.
// The gaps are set at the end (set_gaps), for the labelling returned.
// A certificate does not change the result (the same labels with and without
// --certify); a TRW-S labelling below it is reported instead.
void certify(const Energy& energy, const OptimizeResult& result, const LabelOptions& o, LabelResult& r) {
  const double final_energy = result.energy;
  double bound = 0.0;
  if (energy.labels() <= 2 && energy.beta() >= 0.0 && energy.beta2() >= 0.0) {
    r.optimum = minimize_exact(energy, o.optimizer.schedule.threads).energy;
    bound = *r.optimum;
  } else if (result.lower_bound) {
    bound = *result.lower_bound;
  } else {
    TrwsOptions t = o.optimizer.trws;
    t.upper_bound = final_energy;
    t.tolerance = o.certify_tolerance;
    if (!t.on_sweep) t.on_sweep = o.optimizer.schedule.on_sweep;
    const TrwsResult w = trws(energy, t);
    bound = w.lower_bound;
    r.certify_energy = w.energy;
    if (w.energy < final_energy - 1e-12 * std::max(1.0, std::abs(final_energy)))
      r.warnings.push_back("certify: TRW-S reached a labelling of energy " + format_number(w.energy, 10) +
                           ", below the result's " + format_number(final_energy, 10) +
                           "; the result is kept (--optimizer trws labels with TRW-S)");
  }
  r.lower_bound = bound;
}

// The gaps of the labelling returned (the MAP one, or with decision mpm the
// MPM one), of energy r.final_energy, to the certificate's bound.
void set_gaps(std::size_t sites, LabelResult& r) {
  // The bound is ≤ min U ≤ final_energy: above it only by rounding.
  r.lower_bound = std::min(*r.lower_bound, r.final_energy);
  const double gap = r.final_energy - *r.lower_bound;
  r.gap = gap / std::max(std::abs(r.final_energy), 1e-300);
  r.gap_per_site = gap / static_cast<double>(std::max<std::size_t>(sites, 1));
}

}  // namespace

namespace detail {

std::optional<std::vector<SiteIndex>> run_order(const SiteGraph& graph, SiteOrder order) {
  if (order == SiteOrder::input || (order == SiteOrder::automatic && !has_poor_locality(graph))) return {};
  return breadth_first_order(graph);
}

void restore_input_order(std::span<const SiteIndex> order, LabelResult& r) {
  auto restore = [&](auto& values, std::size_t width) {
    if (values.empty()) return;
    auto renumbered = values;
    for (std::size_t i = 0; i < order.size(); ++i)
      std::copy_n(renumbered.begin() + i * width, width, values.begin() + order[i] * width);
  };
  restore(r.labels, 1);
  restore(r.kmeans_labels, 1);
  restore(r.filtered_labels, 1);
  restore(r.confidence, 1);
  restore(r.marginals.p, static_cast<std::size_t>(std::max(r.marginals.labels, 1)));
}

}  // namespace detail

// The steps of docs/algorithm.md, "Algorithm 1", as stages run one after
// another (each splits its own work between threads).
LabelResult label(const SiteGraph& graph, const Eigen::MatrixXd& y, const LabelOptions& o) {
  check_options(graph, y, o);
  if (const auto order = detail::run_order(graph, o.site_order))
    return detail::run_renumbered(
        graph, y, o, *order, [](const SiteGraph& g, const Eigen::MatrixXd& rows, const LabelOptions& inner) {
          return label(g, rows, inner);
        }, [](LabelResult& r) -> LabelResult& { return r; });
  const int C = o.labels, threads = o.optimizer.schedule.threads;
  const std::function<void(std::string_view)> stage = [&o](std::string_view s) {
    if (o.on_stage) o.on_stage(s);
  };
  LabelResult r;
  r.estimation = resolve_estimation(o.estimation.strategy);
  const bool em = r.estimation == Estimation::em;
  Stopwatch clock;

  stage("kmeans");
  record_clustering(initial_clustering(graph, y, o, r.estimation), r);
  r.seconds.kmeans = clock.lap();

  MixtureResult mixture;  // em: the start is its most probable components
  if (em) {
    stage("mixture");
    mixture = fit_mixture(y, r.kmeans_labels, C, o.mixture);
    record_mixture(mixture, r);
    r.seconds.mixture = clock.lap();
  }

  stage("filter");
  const FilterRule rule = o.filter.value_or(y.cols() == 1 ? FilterRule::median : FilterRule::majority);
  r.filtered_labels = filter_labels(graph, em ? mixture.labels : r.kmeans_labels, C, rule, o.filter_passes, threads);
  r.seconds.filter = clock.lap();

  stage("estimate");
  const EstimationInputs inputs{o.observation, rule, o.filter_passes, em ? &mixture : nullptr, threads};
  EstimatedModel estimated = estimate_model(graph, y, r.filtered_labels, C, o.estimation, inputs);
  r.beta_scale = estimated.report.beta_scale;
  r.warnings.insert(r.warnings.end(), estimated.report.warnings.begin(), estimated.report.warnings.end());
  r.seconds.estimate = clock.lap();

  Optimization opt = optimize_model(graph, y, o, r.filtered_labels, std::move(estimated), stage);
  if (r.estimation == Estimation::ice || r.estimation == Estimation::spatial)
    iterate_estimation(graph, y, o, r.estimation, opt);
  record_optimization(graph, opt, r);
  keep_lowest(opt, threads, r);
  r.seconds.anneal = clock.lap();

  if (o.certify) {
    stage("certify");
    certify(*opt.energy, opt.result, o, r);
    r.seconds.certify = clock.lap();
  }

  r.labels = std::move(opt.result.labels);
  r.final_energy = opt.result.energy;
  r.trace = std::move(opt.result.trace);
  r.completed = !opt.result.stopped;
  r.decision = o.decision;
  r.map_energy = r.final_energy;
  if (o.decision == Decision::mpm || o.confidence) {
    stage("marginals");
    apply_decision(graph, y, *opt.energy, o, r);
    r.seconds.marginals = clock.lap();
  }
  if (r.lower_bound) set_gaps(graph.size(), r);
  r.label_counts = label_counts(r.labels, C);
  if (const std::string empty = empty_labels(r.label_counts); !empty.empty())
    r.warnings.push_back("final labelling: " + empty);
  return r;
}

}  // namespace mrf
