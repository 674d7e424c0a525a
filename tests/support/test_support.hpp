// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Generated graphs and data shared by the engine tests (no mesh library).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <vector>

#include <Eigen/Core>

#include <mrf/anneal.hpp>
#include <mrf/energy.hpp>
#include <mrf/label.hpp>
#include <mrf/labelling.hpp>
#include <mrf/model.hpp>
#include <mrf/random.hpp>
#include <mrf/site_graph.hpp>

namespace mrf::test {

// The paper's pipeline (LabelOptions::paper(): estimation once, 50 annealing
// sweeps) with the Gaussian negative log-likelihood as observation energy, on
// one thread: the settings the accuracy thresholds of the label tests hold for.
inline LabelOptions paper_nll_options() {
  LabelOptions o = LabelOptions::paper();
  o.observation = ObservationEnergy::nll;
  o.optimizer.schedule.threads = 1;
  return o;
}

// A w by h grid on a torus (periodic in both directions), each cell split into
// two triangles: a closed triangle mesh whose interior vertices all have 6
// neighbours. Site (i, j) has index j * w + i.
inline std::vector<Triple> torus_grid_triangles(int w, int h) {
  std::vector<Triple> t;
  auto id = [&](int i, int j) { return static_cast<SiteIndex>(((j + h) % h) * w + (i + w) % w); };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

inline SiteGraph torus_grid(int w, int h) {
  return SiteGraph(static_cast<std::size_t>(w) * h, {}, torus_grid_triangles(w, h));
}

// Standard normal draws (Box–Muller), deterministic for a seed.
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    const double u1 = 1.0 - rng_.uniform(), u2 = rng_.uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  SplitMix64 rng_;
};

// Fraction of sites where a equals b.
inline double agreement(const Labelling& a, const Labelling& b) {
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += a[i] == b[i];
  return static_cast<double>(same) / static_cast<double>(a.size());
}

// Accuracy under the best matching of found labels to the C true labels
// (found labels >= C never match).
inline double best_match_accuracy(const Labelling& found, const Labelling& truth, int C) {
  std::vector<int> perm(static_cast<std::size_t>(C));
  std::iota(perm.begin(), perm.end(), 0);
  double best = 0.0;
  do {
    std::size_t hit = 0;
    for (std::size_t s = 0; s < truth.size(); ++s) hit += found[s] < C && perm[found[s]] == truth[s];
    best = std::max(best, static_cast<double>(hit) / static_cast<double>(truth.size()));
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

// A field sampled from the prior alone at (α, β, β₂) by a long heat-bath
// (Gibbs) run at T = 1.
inline Labelling sample_prior(const SiteGraph& g, const std::vector<double>& alpha, double beta, double beta2,
                             std::uint64_t seed) {
  Model m;
  m.alpha = alpha;
  m.beta = beta;
  m.beta2 = beta2;
  const Energy energy(g, m, Eigen::MatrixXd());
  Labelling x(g.size());
  SplitMix64 rng(seed);
  for (auto& l : x) l = static_cast<Label>(rng.next() % alpha.size());
  AnnealOptions o;
  o.t1 = 1.0;
  o.cooling = 1.0;
  o.iterations = 300;
  o.seed = seed;
  o.update = SiteUpdate::heat_bath;
  return anneal(energy, x, o).labels;
}

// Observations y_s = means[truth_s] + sigma * N(0, 1), n by 1.
inline Eigen::MatrixXd planted_observations(const Labelling& truth, const std::vector<double>& means, double sigma,
                                            std::uint64_t seed) {
  Normal normal(seed);
  Eigen::MatrixXd y(static_cast<Eigen::Index>(truth.size()), 1);
  for (std::size_t s = 0; s < truth.size(); ++s) y(static_cast<Eigen::Index>(s), 0) = means[truth[s]] + sigma * normal();
  return y;
}

}  // namespace mrf::test
