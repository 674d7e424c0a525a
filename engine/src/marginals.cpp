// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/marginals.hpp>

#include <algorithm>
#include <string>

#include <mrf/error.hpp>

#include "anneal_fast_path.hpp"

namespace mrf {

Marginals estimate_marginals(const Energy& energy, Labelling start, const MarginalOptions& o) {
  energy.check(start);
  if (o.burn_in < 0) throw Error("burn-in sweeps must be >= 0");
  if (o.samples < 1) throw Error("sample sweeps must be >= 1");
  if (o.threads < 0) throw Error("threads must be >= 0");
  const std::size_t n = energy.graph().size();
  const int C = energy.labels();
  Marginals out;
  out.labels = C;
  out.p.assign(n * static_cast<std::size_t>(C), 0.0);

  // The sweeps of anneal at constant T = 1: the heat bath draws from the
  // conditional distributions, which ConditionalSums adds up from the first
  // counted sweep on.
  AnnealOptions a;
  a.t1 = 1.0;
  a.cooling = 1.0;
  a.iterations = o.burn_in + o.samples;
  a.seed = o.seed;
  a.update = SiteUpdate::heat_bath;
  a.threads = o.threads;
  a.on_sweep = o.on_sweep;
  const detail::ConditionalSums tally{out.p.data(), o.burn_in + 1};
  const OptimizeResult run = detail::anneal(energy, std::move(start), a, true, tally);
  out.sweeps = run.sweeps;
  out.samples = std::max(0, run.sweeps - o.burn_in);
  out.stopped = run.stopped;

  if (C == 1 || out.samples == 0) {
    // One label is certain; a run stopped in its burn-in has counted nothing,
    // so it gives the uniform distribution.
    std::fill(out.p.begin(), out.p.end(), 1.0 / C);
    return out;
  }
  const double scale = 1.0 / out.samples;
  for (double& v : out.p) v *= scale;
  return out;
}

Labelling mpm_labels(const Marginals& m) {
  const std::size_t n = m.sites();
  Labelling labels(n);
  for (std::size_t s = 0; s < n; ++s) {
    const double* row = m.p.data() + s * m.labels;
    labels[s] = static_cast<Label>(std::max_element(row, row + m.labels) - row);  // the first maximum
  }
  return labels;
}

std::vector<double> label_confidence(const Marginals& m, const Labelling& labels) {
  const std::size_t n = m.sites();
  check_labelling_size(labels, n);
  std::vector<double> confidence(n);
  for (std::size_t s = 0; s < n; ++s) {
    if (labels[s] >= m.labels)
      throw Error("label " + std::to_string(labels[s]) + " of site " + std::to_string(s) + " is not below " +
                  std::to_string(m.labels));
    // Clamped: the sums of a row's values may round a hair above 1.
    confidence[s] = std::clamp(m.at(static_cast<SiteIndex>(s), labels[s]), 0.0, 1.0);
  }
  return confidence;
}

}  // namespace mrf
