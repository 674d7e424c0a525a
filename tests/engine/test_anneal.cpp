// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/anneal.hpp>

#include <gtest/gtest.h>

#include <tuple>

#include <mrf/error.hpp>

#include "anneal_fast_path.hpp"

#include "test_support.hpp"

using namespace mrf;

namespace {

struct Tiny {
  SiteGraph graph{8, {{0, 7}, {3, 6}}, {{0, 1, 2}, {1, 2, 3}, {2, 3, 4}, {4, 5, 6}, {5, 6, 7}, {1, 5, 6}}};
  Model model;
  Eigen::MatrixXd y{8, 1};
  Tiny() {
    model.alpha = {1.0, 1.1, 0.9};
    model.beta = 0.4;
    model.beta2 = 0.3;
    for (int l = 0; l < 3; ++l) model.gaussians.push_back({Eigen::VectorXd::Constant(1, l), Eigen::MatrixXd::Constant(1, 1, 0.6)});
    y << 0.1, 0.4, 1.6, 0.9, 2.2, 1.4, 1.2, 0.0;
  }
};

using test::brute_force_minimum;

// C labels, label l with mean l and variance 0.8, α_l = 1 + 0.1·l, and n
// observations planted in C stripes across a grid w sites wide.
struct Stripes {
  Model model;
  Eigen::MatrixXd y;
};

Stripes stripes(int C, double beta, double beta2, std::size_t n, int w, std::uint64_t seed) {
  Stripes out;
  out.model.beta = beta;
  out.model.beta2 = beta2;
  std::vector<double> means;
  for (int l = 0; l < C; ++l) {
    out.model.alpha.push_back(1.0 + 0.1 * l);
    out.model.gaussians.push_back({Eigen::VectorXd::Constant(1, l), Eigen::MatrixXd::Constant(1, 1, 0.8)});
    means.push_back(l);
  }
  Labelling truth(n);
  for (std::size_t s = 0; s < n; ++s) truth[s] = static_cast<Label>((s % static_cast<std::size_t>(w)) * C / w);
  out.y = test::planted_observations(truth, means, 1.0, seed);
  return out;
}

// The slow schedule of the brute-force tests on Tiny: the lowest of five
// seeded runs (a heuristic: one of them must find the minimum), each of which
// reports the energy of its labels.
OptimizeResult best_slow_anneal(const Energy& e, SiteUpdate update) {
  AnnealOptions o;
  o.t1 = 8.0;
  o.iterations = 2000;
  o.cooling = 0.995;
  o.update = update;
  OptimizeResult best;
  best.energy = INFINITY;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    o.seed = seed;
    OptimizeResult r = anneal(e, Labelling(8, 0), o);
    EXPECT_DOUBLE_EQ(r.energy, e.total(r.labels));
    EXPECT_NEAR(r.trace.back(), r.energy, 1e-9);
    if (r.energy < best.energy) best = std::move(r);
  }
  return best;
}

}  // namespace

TEST(Anneal, SlowScheduleReachesTheBruteForceMinimum) {
  Tiny t;
  const Energy e(t.graph, t.model, t.y);
  for (SiteUpdate update : {SiteUpdate::metropolis, SiteUpdate::heat_bath})
    EXPECT_NEAR(best_slow_anneal(e, update).energy, brute_force_minimum(e), 1e-9);
}

TEST(Anneal, SlowScheduleReachesTheBruteForceMinimumOfAWeightedModel) {
  Tiny t;
  // Weights that move the minimum: the brute-force labelling of the weighted
  // model is not that of the unweighted one.
  const SiteGraph g = t.graph.with_weights({3.0, 0.0}, {0.2, 2.5, 0.0, 4.0, 1.0, 0.5});
  const Energy e(g, t.model, t.y), plain(t.graph, t.model, t.y);
  for (SiteUpdate update : {SiteUpdate::metropolis, SiteUpdate::heat_bath}) {
    const OptimizeResult best = best_slow_anneal(e, update);
    EXPECT_NEAR(best.energy, brute_force_minimum(e), 1e-9);
    EXPECT_GT(plain.total(best.labels), brute_force_minimum(plain) + 1e-6);
  }
}

TEST(Anneal, ReportedEnergiesAreTheRecomputedOnes) {
  const SiteGraph g = test::torus_grid(30, 30);
  Labelling truth(g.size());
  for (std::size_t s = 0; s < g.size(); ++s) truth[s] = static_cast<Label>((s % 30) < 15);
  const Eigen::MatrixXd y = test::planted_observations(truth, {0.0, 1.0}, 1.0, 2);
  Model m;
  m.alpha = {1.0, 1.0};
  m.beta = 0.5;
  m.gaussians = {{Eigen::VectorXd::Constant(1, 0.0), Eigen::MatrixXd::Ones(1, 1)},
                 {Eigen::VectorXd::Constant(1, 1.0), Eigen::MatrixXd::Ones(1, 1)}};
  const Energy e(g, m, y);
  const OptimizeResult r = anneal(e, Labelling(g.size(), 0), {});
  ASSERT_EQ(r.trace.size(), 50u);
  EXPECT_DOUBLE_EQ(r.energy, e.total(r.labels));
  EXPECT_NEAR(r.trace.back(), r.energy, 1e-9 * std::abs(r.energy));
}

// Every sweep kernel (the generic Metropolis loop on 3-site cliques, 2-site
// cliques with and without multiplicities, or both; the count words of the
// fast path on 3-site cliques only, for C up to 8 and where a site's counts
// sum past 255; heat bath) keeps the running energy equal to the energy
// recomputed from the labels after each sweep: a wrong local difference
// shows at once.
TEST(Anneal, EveryKernelKeepsTheEnergyOfItsLabels) {
  const int w = 12, h = 10;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<Pair> grid_pairs, twice;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const SiteIndex s = static_cast<SiteIndex>(j * w + i);
      grid_pairs.push_back({s, static_cast<SiteIndex>(j * w + (i + 1) % w)});
      grid_pairs.push_back({s, static_cast<SiteIndex>(((j + 1) % h) * w + i)});
    }
  twice = grid_pairs;
  twice.insert(twice.end(), grid_pairs.begin(), grid_pairs.begin() + 40);  // some pairs count twice
  // One triangle 300 times over: its sites' counts sum past 255, which the
  // count words hold in fields of 12 bits and more (C <= 5) and not for C = 9
  // (7-bit fields: the generic loop).
  std::vector<Triple> heavy = test::torus_grid_triangles(w, h);
  heavy.insert(heavy.end(), 300, Triple{0, 1, static_cast<SiteIndex>(w)});
  // With a boundary (40 triangles fewer): counts 1 and 2; the closed torus
  // has every count 2.
  std::vector<Triple> open = test::torus_grid_triangles(w, h);
  open.resize(open.size() - 40);
  const std::vector<std::pair<const char*, SiteGraph>> graphs = {
      {"triples", test::torus_grid(w, h)},
      {"triples, counts 1 and 2", SiteGraph(n, {}, open)},
      {"triples, counts over 255", SiteGraph(n, {}, heavy)},
      {"unit pairs", SiteGraph(n, grid_pairs, {})},
      {"pairs", SiteGraph(n, twice, {})},
      {"both", SiteGraph(n, grid_pairs, test::torus_grid_triangles(w, h))}};
  for (const auto& [kind, g] : graphs)
    for (int C : {2, 3, 4, 5, 9})
      for (SiteUpdate update : {SiteUpdate::metropolis, SiteUpdate::heat_bath}) {
        const Stripes m = stripes(C, 0.45, 0.35, n, w, 3);
        const Energy e(g, m.model, m.y);
        AnnealOptions o;
        o.update = update;
        o.iterations = 30;
        int checked = 0;
        std::size_t changes = 0;
        o.on_sweep = [&](const SweepInfo& info) {
          changes += info.changes;
          EXPECT_NEAR(info.energy, e.total(*info.labels), 1e-9 * std::max(1.0, std::abs(info.energy)))
              << kind << ", C = " << C << ", sweep " << info.sweep;
          ++checked;
          return true;
        };
        anneal(e, Labelling(n, 0), o);
        EXPECT_EQ(checked, 30);
        // The run must have moved: a kernel that changes nothing keeps its energy trivially.
        EXPECT_GT(changes, n / 4) << kind << ", C = " << C;
      }
}

// A site whose neighbours' clique counts sum past 65535 (a hub of 40,000
// triangles, its ring all of one label, so that one label's count alone is
// 80,000) still gets its exact local differences for C ≤ 3.
TEST(Anneal, HubSiteOfManyCliquesKeepsTheEnergyOfItsLabels) {
  const SiteIndex ring = 40000;
  std::vector<Triple> fan;
  for (SiteIndex i = 0; i < ring; ++i) fan.push_back({0, 1 + i, 1 + (i + 1) % ring});
  const SiteGraph g(ring + 1, {}, fan);
  for (int C : {2, 3}) {
    Model m;
    m.beta = 0.3;
    std::vector<double> means;
    for (int l = 0; l < C; ++l) {
      m.alpha.push_back(1.0);
      m.gaussians.push_back({Eigen::VectorXd::Constant(1, l), Eigen::MatrixXd::Ones(1, 1)});
      means.push_back(l);
    }
    Labelling truth(g.size(), static_cast<Label>(C - 1));
    truth[0] = 0;  // the hub
    const Energy e(g, m, test::planted_observations(truth, means, 1.0, 5));
    AnnealOptions o;
    o.iterations = 10;
    o.on_sweep = [&](const SweepInfo& info) {
      EXPECT_NEAR(info.energy, e.total(*info.labels), 1e-9 * std::abs(info.energy)) << "C = " << C;
      return true;
    };
    anneal(e, truth, o);
  }
}

TEST(Anneal, SameSeedSameLabelsAndCallbackCanStop) {
  Tiny t;
  const Energy e(t.graph, t.model, t.y);
  AnnealOptions o;
  o.seed = 99;
  EXPECT_EQ(anneal(e, Labelling(8, 1), o).labels, anneal(e, Labelling(8, 1), o).labels);
  int calls = 0;
  o.on_sweep = [&](const SweepInfo& info) {
    ++calls;
    EXPECT_EQ(info.sweep, calls);
    EXPECT_NEAR(info.temperature, 4.0 * std::pow(0.97, info.sweep - 1), 1e-12);
    return info.sweep < 5;
  };
  const OptimizeResult r = anneal(e, Labelling(8, 1), o);
  EXPECT_EQ(calls, 5);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.sweeps, 5);
  EXPECT_EQ(r.trace.size(), 5u);
}

TEST(Anneal, SameResultForAnyThreadCount) {
  const SiteGraph g = test::torus_grid(300, 200);  // several blocks per colour class
  Labelling truth(g.size());
  for (std::size_t s = 0; s < g.size(); ++s) truth[s] = static_cast<Label>((s % 300) / 100);
  const Eigen::MatrixXd y = test::planted_observations(truth, {0.0, 1.0, 2.0}, 1.0, 12);
  Model m;
  m.alpha = {1.0, 1.0, 1.0};
  m.beta = 0.3;
  for (int l = 0; l < 3; ++l) m.gaussians.push_back({Eigen::VectorXd::Constant(1, l), Eigen::MatrixXd::Ones(1, 1)});
  const Energy e(g, m, y);
  for (SiteUpdate update : {SiteUpdate::metropolis, SiteUpdate::heat_bath}) {
    AnnealOptions o;
    o.update = update;
    o.seed = 4;
    o.threads = 1;
    const OptimizeResult one = anneal(e, Labelling(g.size(), 0), o);
    for (int threads : {2, 3, 8}) {
      o.threads = threads;
      const OptimizeResult many = anneal(e, Labelling(g.size(), 0), o);
      EXPECT_EQ(many.labels, one.labels) << threads;
      EXPECT_EQ(many.trace, one.trace) << threads;
    }
  }
}

// A callback that throws (a caller's interruption) ends the run with its
// exception on any thread count: the sweep threads are released, not left
// waiting for the next sweep.
TEST(Anneal, ExceptionFromTheCallbackPropagatesOnEveryThreadCount) {
  const SiteGraph g = test::torus_grid(300, 200);
  Model m;
  m.alpha = {1.0, 1.0};
  m.beta = 0.3;
  for (int l = 0; l < 2; ++l) m.gaussians.push_back({Eigen::VectorXd::Constant(1, l), Eigen::MatrixXd::Ones(1, 1)});
  const Energy e(g, m, Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(g.size()), 1, 0.5));
  struct Interrupted {};
  for (int threads : {1, 2, 4}) {
    AnnealOptions o;
    o.threads = threads;
    o.iterations = 50;
    int calls = 0;
    o.on_sweep = [&](const SweepInfo& info) {
      ++calls;
      if (info.sweep == 3) throw Interrupted{};
      return true;
    };
    EXPECT_THROW(anneal(e, Labelling(g.size(), 0), o), Interrupted) << threads;
    EXPECT_EQ(calls, 3) << threads;
  }
}

// The fast path (3-site cliques only: a count word per site, updated as
// labels change) must make the decisions and the sums of the generic kernel:
// the same labels, trace and energy on the same model and seed. A
// 300-triangle fan beside the torus makes its hub's counts sum past 255
// (fields of 12 bits and more for C <= 5; C = 8 and 9 run the generic loop on
// it, as CountedMetropolis::applies says); the open torus has counts 1 and 2.
TEST(Anneal, FastPathMakesTheDecisionsOfTheGenericKernel) {
  const int w = 300, h = 200;
  std::vector<Triple> base = test::torus_grid_triangles(w, h);
  std::vector<Triple> open = base;
  open.resize(open.size() - 40);
  const SiteIndex hub = static_cast<SiteIndex>(w * h), rim = hub + 1;
  std::vector<Triple> fan = base;
  for (SiteIndex k = 0; k < 300; ++k) fan.push_back({hub, rim + k, rim + (k + 1) % 300});
  int fast = 0;
  for (const auto& [name, tri, n] : {std::tuple{"closed", base, std::size_t(w * h)},
                                      std::tuple{"open", open, std::size_t(w * h)},
                                      std::tuple{"fan", fan, std::size_t(w * h + 301)}}) {
    const SiteGraph g(n, {}, tri);
    for (int C : {2, 3, 4, 5, 8, 9}) {
      const Stripes m = stripes(C, 0.4, 0.0, n, w, 5);
      const Energy e(g, m.model, m.y);
      for (int threads : {1, 2}) {
        AnnealOptions o;
        o.iterations = 20;
        o.seed = 9;
        o.threads = threads;
        fast += detail::CountedMetropolis::applies(e, o);
        std::size_t changes = 0;
        o.on_sweep = [&](const SweepInfo& info) { return changes += info.changes, true; };
        const OptimizeResult x = detail::anneal(e, Labelling(n, 0), o, true);
        const OptimizeResult z = detail::anneal(e, Labelling(n, 0), o, false);
        EXPECT_EQ(x.labels, z.labels) << name << ", C = " << C << ", threads " << threads;
        EXPECT_EQ(x.trace, z.trace) << name << ", C = " << C << ", threads " << threads;
        EXPECT_EQ(x.energy, z.energy) << name << ", C = " << C << ", threads " << threads;
        EXPECT_GT(changes, n / 4) << name << ", C = " << C;  // both runs moved
      }
    }
  }
  EXPECT_EQ(fast, 2 * (6 + 6 + 4));  // the cases where the fast path ran
}

TEST(Anneal, RejectsBadOptions) {
  Tiny t;
  const Energy e(t.graph, t.model, t.y);
  AnnealOptions o;
  o.t1 = 0.0;
  EXPECT_THROW(anneal(e, Labelling(8, 0), o), Error);
  o = {};
  o.cooling = -1.0;
  EXPECT_THROW(anneal(e, Labelling(8, 0), o), Error);
  EXPECT_THROW(anneal(e, Labelling(7, 0), {}), Error);
}
