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

// The lowest-energy labelling of a tiny model, by enumerating all C^n
// labellings with U's clique sums (Energy::total); ties: the first in the
// enumeration (site 0 the fastest digit).
struct BruteForce {
  Labelling labels;
  double energy = INFINITY;
};
inline BruteForce brute_force(const Energy& e) {
  const std::size_t n = e.graph().size();
  const int C = e.labels();
  std::size_t states = 1;
  for (std::size_t s = 0; s < n; ++s) states *= static_cast<std::size_t>(C);
  Labelling x(n);
  BruteForce best;
  for (std::size_t code = 0; code < states; ++code) {
    std::size_t c = code;
    for (std::size_t s = 0; s < n; ++s) x[s] = static_cast<Label>(c % C), c /= C;
    if (const double u = e.total(x); u < best.energy) best = {x, u};
  }
  return best;
}
inline double brute_force_minimum(const Energy& e) { return brute_force(e).energy; }

// A tiny random model: n sites, random triangles and pairs, C Gaussians on a
// 1-d observation, β, β₂ of magnitude up to 1.5 and 1 with the sign of `sign`;
// weighted: clique weights in [0, 3), a fifth of them 0.
struct RandomModel {
  SiteGraph graph;
  Model model;
  Eigen::MatrixXd y;
};
inline RandomModel random_model(std::uint64_t seed, int n, int C, bool weighted = false, double sign = 1.0) {
  SplitMix64 rng(seed);
  auto pick = [&] { return static_cast<SiteIndex>(rng.next() % static_cast<std::uint64_t>(n)); };
  std::vector<Triple> triples;
  std::vector<Pair> pairs;
  for (int i = 0; i < n; ++i) {
    const SiteIndex a = pick(), b = pick(), c = pick();
    if (a != b && b != c && a != c) triples.push_back({a, b, c});
    if (a != b && rng.uniform() < 0.5) pairs.push_back({a, b});
  }
  RandomModel r{SiteGraph(static_cast<std::size_t>(n), pairs, triples), {}, Eigen::MatrixXd(n, 1)};
  r.model.beta = sign * 1.5 * rng.uniform();
  r.model.beta2 = sign * rng.uniform();
  for (int l = 0; l < C; ++l) {
    r.model.alpha.push_back(rng.uniform() - 0.5);
    r.model.gaussians.push_back(
        {Eigen::VectorXd::Constant(1, l + 0.3 * rng.uniform()), Eigen::MatrixXd::Constant(1, 1, 0.2 + rng.uniform())});
  }
  for (int s = 0; s < n; ++s) r.y(s, 0) = C * rng.uniform();
  if (weighted) {
    auto weight = [&] { return rng.uniform() < 0.2 ? 0.0 : 3.0 * rng.uniform(); };
    std::vector<double> w2(pairs.size()), w3(triples.size());
    for (double& w : w2) w = weight();
    for (double& w : w3) w = weight();
    r.graph = r.graph.with_weights(w2, w3);
  }
  return r;
}

}  // namespace mrf::test
