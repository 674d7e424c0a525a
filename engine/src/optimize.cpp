// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/optimize.hpp>

#include <string>

#include <mrf/error.hpp>

namespace mrf {

OptimizeOptions resolve_optimizer(const Energy& energy, OptimizeOptions o) {
  if (o.method != Optimizer::automatic) return o;
  if (energy.beta() >= 0.0 && energy.beta2() >= 0.0) {
    o.method = energy.labels() <= 2 ? Optimizer::exact : Optimizer::expansion;
  } else {
    o.method = Optimizer::anneal;
    o.polish = true;
  }
  return o;
}

namespace {

OptimizeResult run(const Energy& energy, Labelling labels, const OptimizeOptions& o, double start_energy) {
  switch (o.method) {
    case Optimizer::anneal:
    case Optimizer::gibbs: {
      // A hot or short schedule can end above an energy it passed through:
      // the lowest labelling seen, the start or one after a sweep, is kept
      // (copied when it improves, n bytes against a sweep's n site updates)
      // and is the one polished.
      AnnealOptions a = o.schedule;
      a.update = o.method == Optimizer::anneal ? SiteUpdate::metropolis : SiteUpdate::heat_bath;
      Labelling best = labels;
      double best_energy = start_energy;
      int best_sweep = 0;
      a.on_sweep = [&, user = o.schedule.on_sweep](const SweepInfo& info) {
        if (info.energy <= best_energy) best = *info.labels, best_energy = info.energy, best_sweep = info.sweep;
        return !user || user(info);
      };
      OptimizeResult r = anneal(energy, std::move(labels), a);
      if (best_sweep < r.sweeps) {
        const double e = energy.total(best, o.schedule.threads);
        if (e < r.energy) r.labels = std::move(best), r.energy = e, r.start_kept = best_sweep == 0;
      }
      if (!o.polish || r.stopped) return r;
      OptimizeResult p = icm(energy, std::move(r.labels), IcmOptions{o.max_icm_sweeps, {}});
      r.start_kept = r.start_kept && p.energy >= r.energy;  // the polish changed nothing
      r.trace.insert(r.trace.end(), p.trace.begin(), p.trace.end());
      r.labels = std::move(p.labels);
      r.energy = p.energy;
      r.sweeps += p.sweeps;
      return r;
    }
    case Optimizer::icm: return icm(energy, std::move(labels), IcmOptions{o.max_icm_sweeps, o.schedule.on_sweep});
    case Optimizer::exact: {
      OptimizeResult r = minimize_exact(energy, o.schedule.threads);
      r.lower_bound = r.energy;
      return r;
    }
    case Optimizer::trws: {
      TrwsOptions t = o.trws;
      if (!t.on_sweep) t.on_sweep = o.schedule.on_sweep;
      TrwsResult w = trws(energy, t);
      OptimizeResult r;
      r.labels = std::move(w.labels);
      r.energy = w.energy;
      r.trace = std::move(w.energy_trace);
      r.sweeps = w.iterations;
      r.stopped = w.stopped;
      r.lower_bound = w.lower_bound;
      return r;
    }
    case Optimizer::expansion:
      return alpha_expansion(energy, std::move(labels), ExpansionOptions{o.max_expansion_cycles, o.schedule.on_sweep, o.schedule.threads});
    case Optimizer::automatic: break;  // resolved before
  }
  throw Error("unknown optimizer");
}

}  // namespace

OptimizeResult optimize(const Energy& energy, Labelling labels, const OptimizeOptions& options) {
  const OptimizeOptions o = resolve_optimizer(energy, options);
  const double start_energy = energy.total(labels, o.schedule.threads);
  Labelling start = labels;
  OptimizeResult r = run(energy, std::move(labels), o, start_energy);
  r.start_energy = start_energy;
  if (r.energy > start_energy) {
    r.labels = std::move(start);
    r.energy = start_energy;
    r.start_kept = true;
  }
  return r;
}

}  // namespace mrf
