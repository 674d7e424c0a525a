// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/label.hpp>

#include <algorithm>
#include <chrono>
#include <exception>
#include <future>
#include <thread>
#include <memory>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Cholesky>

#include <mrf/energy.hpp>
#include <mrf/error.hpp>
#include <mrf/random.hpp>

namespace mrf {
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

}  // namespace

std::string_view to_string(Estimation e) {
  switch (e) {
    case Estimation::paper: return "paper";
    case Estimation::ice: return "ice";
    case Estimation::em: return "em";
    case Estimation::automatic: return "auto";
    case Estimation::spatial: return "spatial";
  }
  return "paper";
}

Estimation parse_estimation(std::string_view name) {
  if (name == "paper") return Estimation::paper;
  if (name == "ice") return Estimation::ice;
  if (name == "em") return Estimation::em;
  if (name == "auto") return Estimation::automatic;
  if (name == "spatial") return Estimation::spatial;
  throw Error("unknown estimation strategy '" + std::string(name) + "' (expected paper, ice, em, spatial or auto)");
}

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

// The factor by which β, β₂ must grow for spatial's island bound. A site of
// label a inside a region of a becomes a single-site island of label b when
// its observation favours b by more than the prior cost of standing alone,
// 2βA_s + 2β₂B_s (A_s, B_s: the site's 3- and 2-site clique counts summed over
// its neighbours). With y_s ~ N(μ_a, Σ_a) the log-likelihood gain is about
// δZ − δ²/2, δ the Mahalanobis distance of μ_b from μ_a, so the chance is
// P(Z > t/δ + δ/2) at cost t. The factor makes the median site's cost at
// least δ(q − δ/2) for every ordered pair, q = the normal quantile of 1/n:
// about one island expected in the whole graph, whatever its size (the
// estimate's β leaves islands at a rate per site, so their number grows with n).
double island_scale(const SiteGraph& graph, const std::vector<Gaussian>& gaussians, double beta, double beta2) {
  const std::size_t n = graph.size();
  if (n < 2 || gaussians.size() < 2) return 1.0;
  std::vector<double> cost;
  cost.reserve(n);
  for (SiteIndex s = 0; s < n; ++s) {
    double a = 0.0, b = 0.0;
    for (const NeighbourCliques& c : graph.cliques_with(s)) a += c.triples, b += c.pairs;
    if (a + b > 0.0) cost.push_back(2.0 * beta * a + 2.0 * beta2 * b);
  }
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

// α, β re-estimated from a labelling for ICE: Derin–Elliott, or maximum
// pseudo-likelihood when Derin–Elliott finds no usable set of equations.
PriorEstimate reestimate_prior(const SiteGraph& graph, const Labelling& labels, int C, const LabelOptions& o,
                               bool& used_mpl) {
  PriorEstimate de = estimate_prior(graph, labels, C, o.derin_elliott);
  used_mpl = de.fallback;
  if (!de.fallback) return de;
  return estimate_prior_mpl(graph, labels, C, o.pseudo_likelihood);
}

}  // namespace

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

LabelResult label(const SiteGraph& graph, const Eigen::MatrixXd& y, const LabelOptions& o) {
  const std::size_t n = graph.size();
  const int C = o.labels;
  if (static_cast<std::size_t>(y.rows()) != n)
    throw Error("attribute has " + std::to_string(y.rows()) + " rows for " + std::to_string(n) + " sites");
  if (y.cols() < 1) throw Error("attribute has no columns");
  if (C < 1 || C > max_labels)
    throw Error("number of labels must be in [1, " + std::to_string(max_labels) + "], got " + std::to_string(C));
  if (static_cast<std::size_t>(C) > n)
    throw Error("number of labels " + std::to_string(C) + " exceeds the " + std::to_string(n) + " sites");
  if (o.alpha && static_cast<int>(o.alpha->size()) != C)
    throw Error("alpha has " + std::to_string(o.alpha->size()) + " values for " + std::to_string(C) + " labels");
  auto stage = [&](std::string_view s) {
    if (o.on_stage) o.on_stage(s);
  };

  LabelResult r;
  if (o.spatial_iterations < 1) throw Error("spatial iterations must be >= 1");
  if (!(o.spatial_beta_scale > 0.0) || !std::isfinite(o.spatial_beta_scale))
    throw Error("spatial beta scale must be > 0");
  const Estimation strategy = o.estimation != Estimation::automatic ? o.estimation : Estimation::spatial;
  r.estimation = strategy;
  // With more than one thread on a large graph, work that does not wait for
  // the stage before runs beside it (same results): the annealing's colour
  // classes, which depend on the graph only, are computed on another thread
  // while k-means, the filter and the estimation run on this one.
  const int threads = o.optimizer.schedule.threads;
  const bool concurrent =
      n >= 65536 && (threads > 1 || (threads == 0 && std::thread::hardware_concurrency() > 1));
  std::future<void> colouring;  // waited for by its destructor on every path
  if (concurrent && (o.optimizer.method == Optimizer::anneal || o.optimizer.method == Optimizer::gibbs))
    colouring = std::async(std::launch::async, [&graph] { graph.colour_classes(); });
  Stopwatch clock;
  stage("kmeans");
  int smoothing_passes = o.smoothing_passes.value_or(strategy == Estimation::spatial ? 2 : 0);
  if (smoothing_passes < 0) throw Error("smoothing passes must be >= 0");
  const KMeansOptions kmeans_options{o.kmeans_iterations, o.seed, threads, o.kmeans_restarts};
  KMeansResult km;
  if (smoothing_passes > 0) {
    // k-means on neighbour-averaged observations: on a spatially coherent
    // field the averaging divides the noise, not the contrast between regions.
    // C is still bounded by the distinct raw values (averaging creates new ones).
    if (y.allFinite()) {
      const std::size_t distinct = count_distinct_rows(y, static_cast<std::size_t>(C));
      if (distinct < static_cast<std::size_t>(C))
        throw Error("number of labels " + std::to_string(C) + " exceeds the " + std::to_string(distinct) +
                    " distinct attribute values");
    }
    Eigen::MatrixXd smooth = y, next(y.rows(), y.cols());
    for (int pass = 0; pass < smoothing_passes; ++pass) {
      // Column by column on plain arrays (column-major storage): a row
      // expression per site would allocate.
      for (Eigen::Index j = 0; j < y.cols(); ++j) {
        const double* from = smooth.col(j).data();
        double* to = next.col(j).data();
        for (SiteIndex s = 0; s < n; ++s) {
          double sum = from[s];
          for (SiteIndex t : graph.neighbours(s)) sum += from[t];
          to[s] = sum / static_cast<double>(1 + graph.degree(s));
        }
      }
      smooth.swap(next);
    }
    // Averaging can also merge values (one pass makes a tetrahedron's four
    // equal): then the raw values, which allow C, are clustered.
    if (count_distinct_rows(smooth, static_cast<std::size_t>(C)) >= static_cast<std::size_t>(C)) {
      km = kmeans(smooth, C, kmeans_options);
    } else {
      r.warnings.push_back("neighbour averaging leaves fewer than " + std::to_string(C) +
                           " distinct values; k-means ran on the raw observations");
      smoothing_passes = 0;
    }
  }
  if (smoothing_passes == 0) km = kmeans(y, C, kmeans_options);
  r.smoothing_passes = smoothing_passes;
  r.kmeans_labels = std::move(km.labels);
  r.kmeans_restarts = km.restarts;
  r.kmeans_restart = km.restart;
  r.kmeans_sum_of_squares = km.sum_of_squares;
  r.seconds.kmeans = clock.lap();

  MixtureResult mixture;
  if (strategy == Estimation::em) {
    stage("mixture");
    mixture = fit_mixture(y, r.kmeans_labels, C, o.mixture);
    r.mixture_iterations = mixture.iterations;
    r.mixture_converged = mixture.converged;
    r.mixture_log_likelihood = mixture.log_likelihood;
    r.mixture_weights = mixture.weights;
    r.warnings.insert(r.warnings.end(), mixture.warnings.begin(), mixture.warnings.end());
    r.seconds.mixture = clock.lap();
  }

  stage("filter");
  const FilterRule rule = o.filter.value_or(y.cols() == 1 ? FilterRule::median : FilterRule::majority);
  r.filtered_labels =
      filter_labels(graph, strategy == Estimation::em ? mixture.labels : r.kmeans_labels, C, rule, o.filter_passes,
                    o.optimizer.schedule.threads);
  r.seconds.filter = clock.lap();

  stage("estimate");
  r.model.observation = o.observation;
  // Estimation::spatial: every α = alpha1; β (β₂) by pseudo-likelihood with α
  // held, on the filtered per-site maximum-likelihood classification under the
  // given Gaussians (a field as noisy as the data make it, unlike the smoothed
  // k-means labels, whose β would be ridge-bounded and over-smooth).
  auto spatial_prior = [&](const std::vector<Gaussian>& gaussians) {
    PseudoLikelihoodOptions po = o.pseudo_likelihood;
    const std::vector<double> alpha = o.alpha.value_or(std::vector<double>(static_cast<std::size_t>(C), po.alpha1));
    po.alpha = alpha;
    const Eigen::MatrixXd logd = gaussian_log_densities(y, gaussians);
    Labelling cls(n);
    for (std::size_t s = 0; s < n; ++s) {
      int best = 0;
      for (int l = 1; l < C; ++l)
        if (logd(static_cast<Eigen::Index>(s), l) - alpha[l] > logd(static_cast<Eigen::Index>(s), best) - alpha[best])
          best = l;
      cls[s] = static_cast<Label>(best);
    }
    cls = filter_labels(graph, std::move(cls), C, rule, o.filter_passes, o.optimizer.schedule.threads);
    r.prior = estimate_prior_mpl(graph, cls, C, po);
    double scale = o.spatial_beta_scale;
    if (o.spatial_island_bound) scale *= island_scale(graph, gaussians, r.prior.beta * scale, r.prior.beta2 * scale);
    r.prior.beta *= scale;
    r.prior.beta2 *= scale;
    r.beta_scale = scale;
    r.model.alpha = alpha;
  };
  if (strategy == Estimation::em) {
    // μ, Σ and α = −ln w from the mixture; β by pseudo-likelihood on the
    // filtered field with α held at the value the labelling will use.
    r.model.gaussians = mixture.gaussians;
    std::vector<double> alpha(static_cast<std::size_t>(C));
    for (int l = 0; l < C; ++l) alpha[l] = -std::log(mixture.weights[l]);
    r.model.alpha = o.alpha.value_or(alpha);
    PseudoLikelihoodOptions po = o.pseudo_likelihood;
    po.alpha = r.model.alpha;
    r.prior = estimate_prior_mpl(graph, r.filtered_labels, C, po);
  } else if (strategy == Estimation::spatial) {
    r.model.gaussians = estimate_gaussians(y, r.filtered_labels, C, o.gaussian, r.warnings);
    spatial_prior(r.model.gaussians);
  } else {
    // The two estimates are independent: the Gaussians are estimated on a
    // second thread meanwhile.
    if (concurrent) {
      std::vector<std::string> gaussian_warnings;
      auto gaussians = std::async(std::launch::async, [&] {
        return estimate_gaussians(y, r.filtered_labels, C, o.gaussian, gaussian_warnings);
      });
      std::exception_ptr prior_error;
      try {
        r.prior = estimate_prior(graph, r.filtered_labels, C, o.derin_elliott);
      } catch (...) {
        prior_error = std::current_exception();
      }
      r.model.gaussians = gaussians.get();  // its error first, as when run in sequence
      if (prior_error) std::rethrow_exception(prior_error);
      r.warnings.insert(r.warnings.end(), gaussian_warnings.begin(), gaussian_warnings.end());
    } else {
      r.model.gaussians = estimate_gaussians(y, r.filtered_labels, C, o.gaussian, r.warnings);
      r.prior = estimate_prior(graph, r.filtered_labels, C, o.derin_elliott);
    }
    r.model.alpha = o.alpha.value_or(r.prior.alpha);
  }
  std::vector<std::string> prior_warnings = r.prior.warnings;
  r.model.beta = o.beta.value_or(r.prior.beta);
  r.model.beta2 = o.beta2.value_or(r.prior.beta2);
  auto energy = std::make_unique<Energy>(graph, r.model, y, threads);
  r.seconds.estimate = clock.lap();

  OptimizeOptions requested = o.optimizer;
  requested.schedule.seed = mix64(o.seed ^ 0x616e6e65616cULL);  // independent of the k-means stream
  // Resolves `auto` for the current model (β may change between ICE rounds).
  bool cut_fallback = false;
  auto resolved = [&](const Energy& e) {
    OptimizeOptions oo = requested;
    if (oo.method == Optimizer::automatic) {
      oo = resolve_optimizer(e, oo);
      if (oo.method == Optimizer::anneal) cut_fallback = true;
    }
    return oo;
  };
  OptimizeOptions oo = resolved(*energy);
  stage(to_string(oo.method));  // the optimizer that runs, `auto` resolved
  if (colouring.valid()) colouring.get();  // its error, if any, here
  OptimizeResult opt = optimize(*energy, r.filtered_labels, oo);
  r.estimation_iterations = 1;
  if (strategy == Estimation::ice || strategy == Estimation::spatial) {
    // Iterated conditional estimation: every parameter re-estimated from the
    // current labelling (caller-given ones kept), then a new labelling from
    // it, until (almost) no label changes. spatial_iterations > 1: the same on
    // the Gaussians only, α and β kept.
    const bool ice = strategy == Estimation::ice;
    const std::string name = ice ? "ice" : "spatial";
    const int max_iterations = ice ? o.ice_max_iterations : o.spatial_iterations;
    for (int it = 2; it <= max_iterations; ++it) {
      Model next_model = r.model;
      std::vector<std::string> gaussian_warnings;
      next_model.gaussians = estimate_gaussians(y, opt.labels, C, o.gaussian, gaussian_warnings);
      bool used_mpl = false;
      PriorEstimate prior = r.prior;
      if (ice && o.ice_reestimate_prior) {
        prior = reestimate_prior(graph, opt.labels, C, o, used_mpl);
        ++r.prior_reestimations;
        r.pseudo_likelihood_fallbacks += used_mpl;
      }
      next_model.alpha = o.alpha.value_or(prior.alpha);
      next_model.beta = o.beta.value_or(prior.beta);
      next_model.beta2 = o.beta2.value_or(prior.beta2);
      auto next_energy = std::make_unique<Energy>(graph, next_model, y, threads);
      OptimizeOptions next_oo = resolved(*next_energy);
      next_oo.schedule.seed = mix64(requested.schedule.seed + static_cast<std::uint64_t>(it));
      OptimizeResult next = optimize(*next_energy, opt.labels, next_oo);
      // Collapse guard: a label the current labelling uses must not vanish.
      const std::vector<std::size_t> before = label_counts(opt.labels, C), after = label_counts(next.labels, C);
      int vanished = -1;
      for (int l = 0; l < C && vanished < 0; ++l)
        if (before[l] > 0 && after[l] == 0) vanished = l;
      if (vanished >= 0) {
        r.warnings.push_back(name + ": label " + std::to_string(vanished) + " vanished in labelling " +
                             std::to_string(it) + "; kept labelling " + std::to_string(it - 1) + " and its model");
        break;
      }
      std::size_t changed = 0;
      for (std::size_t s = 0; s < n; ++s) changed += next.labels[s] != opt.labels[s];
      opt = std::move(next);
      r.model = std::move(next_model);
      r.prior = std::move(prior);
      prior_warnings = r.prior.warnings;
      energy = std::move(next_energy);
      oo = next_oo;
      r.estimation_iterations = it;
      if (static_cast<double>(changed) <= o.ice_tolerance * static_cast<double>(n)) break;
    }
    if (r.pseudo_likelihood_fallbacks > 0)
      r.warnings.push_back("ice: Derin-Elliott found no usable equations on " +
                           std::to_string(r.pseudo_likelihood_fallbacks) + " of " +
                           std::to_string(r.prior_reestimations) +
                           " labellings; alpha and beta were estimated by maximum pseudo-likelihood there");
  }
  r.warnings.insert(r.warnings.end(), prior_warnings.begin(), prior_warnings.end());
  if (graph.pairs().empty() && graph.triples().empty() && n > 1)
    r.warnings.push_back("the site graph has no cliques: there is no spatial prior, and the labelling is the "
                         "per-site classification of the observations");
  if (r.model.beta < 0.0 || r.model.beta2 < 0.0)
    r.warnings.push_back("beta < 0: the prior favours label changes between neighbours");
  if (cut_fallback)
    r.warnings.push_back("beta < 0: minimum cuts cannot represent the model; annealing with a polish instead");
  r.optimizer = oo.method;
  r.polished = oo.polish && (oo.method == Optimizer::anneal || oo.method == Optimizer::gibbs);
  r.kmeans_energy = energy->total(r.kmeans_labels, threads);
  // The k-means labels are a start too, and the filter can raise U above
  // theirs: the result is the lowest of the optimizer's result, its start
  // (kept by optimize) and the k-means labels.
  r.start_energy = opt.start_energy;
  if (opt.start_kept) r.kept_start = "start";
  if (r.kmeans_energy < opt.energy) {
    opt.labels = r.kmeans_labels;
    opt.energy = r.kmeans_energy;
    r.kept_start = "kmeans";
  }
  if (!r.kept_start.empty())
    r.warnings.push_back("the optimizer reached no labelling below the " +
                         std::string(r.kept_start == "kmeans" ? "k-means labels" : "labels it started from") +
                         "; they are the result");
  r.seconds.anneal = clock.lap();

  if (o.certify) {
    stage("certify");
    r.optimum = minimize_exact(*energy).energy;
    r.gap = (opt.energy - *r.optimum) / std::max(std::abs(*r.optimum), 1e-300);
    r.seconds.certify = clock.lap();
  }

  r.labels = std::move(opt.labels);
  r.final_energy = opt.energy;
  r.trace = std::move(opt.trace);
  r.completed = !opt.stopped;
  r.label_counts = label_counts(r.labels, C);
  if (const std::string empty = empty_labels(r.label_counts); !empty.empty())
    r.warnings.push_back("final labelling: " + empty);
  return r;
}

}  // namespace mrf
