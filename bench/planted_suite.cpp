// SPDX-License-Identifier: GPL-3.0-or-later
// Planted-partition accuracy suite.
//
//   bench_planted_suite [--cases] [--only SUBSTRING] [--no-auto] [--oracle] [--subdivide L] [--mpm]
//     --cases  also prints one line per case
//     --only   runs only the strategies whose name contains SUBSTRING (and the default)
//     --no-auto  skips the automatic choice of C
//     --oracle   also labels every case with the true Gaussians and equal α by a
//                cut started from the truth, for a grid of β (and α, β by MPL on
//                the truth): what the MAP of this model can reach with perfect
//                estimates
//     --subdivide  Loop-subdivides every mesh L times first (each level has
//                about 4× the vertices): the same slabs on finer meshes, where
//                a boundary's ring of sites is a smaller share of the mesh
//     --mpm      instead of the strategies: on the cases of Δμ/σ ≤ 1.2, the
//                default strategy's MAP labelling against the MPM labellings
//                of its posterior marginals (Gibbs sampling at T = 1 from the
//                MAP labelling, mrf::estimate_marginals) for a few sampler
//                settings (mpm: label()'s; /1000: 1000 counted sweeps;
//                /raised: the β the island bound raised, which the MAP
//                labelling uses), and the calibration of the confidence:
//                sites by bin of confidence against the fraction labelled right;
//                with --oracle also the MAP and the MPM labelling of the true
//                Gaussians (equal α) at the best β of a grid for each case
//
// Cases: meshes elephant.off, dino.off, lion-head.off (vertex sites) ×
// C ∈ {2, 3, 4, 5} × region sizes {balanced, unbalanced 4:1} × Δμ/σ ∈ {0.8, 1,
// 1.2, 2} for scalar attributes (d = 1), and Δμ/σ ∈ {1, 2} for vector
// attributes d ∈ {2, 3}: 192 cases, one seed each (the case number).
//
// Truth: C slabs along the longest bounding-box axis, cut at quantiles of the
// vertex coordinate; balanced = equal counts, unbalanced = counts in
// proportion C, …, 1 scaled linearly so that the largest is 4× the smallest
// (C = 2: 80/20). Attribute, σ = 1: d = 1, y = μ_l + N(0, σ²) with μ_l = l·Δμ;
// d ≥ 2, the C means on a circle in the first two coordinates with
// neighbouring means Δμ apart (C = 2: two points Δμ apart), isotropic noise in
// all d coordinates (the third is noise only).
//
// Strategies: estimation {paper, ice, em} × optimizer {anneal (the paper),
// anneal + ICM polish, exact (C = 2) / expansion (C > 2) by Optimizer::automatic},
// plus auto/cut (Estimation::automatic = spatial: the command line's default),
// spatial/cut, spatial/anneal, spatial3/cut (spatial_iterations = 3),
// old-auto/cut (em for C <= 2, paper above), iceG/cut
// (ICE re-estimating the Gaussians only) and
// s2/paper/cut (k-means on twice neighbour-averaged observations); default model
// options otherwise (nll observation, one filter pass), one thread, seed =
// case. Per run: accuracy under the best one-to-one label matching (all C!
// permutations), regions (mrf::find_regions) over the true region count, and
// for C = 2 the energy gap to the exact minimum (certify). The summary gives
// medians of these by factor, the accuracy goals for the command line's
// default strategy, and the time of each strategy.
//
// Automatic C: for every case, the default strategy labels with C = 2 … 8 and
// each labelling is scored by every criterion of mrf::score_labelling (bic, icl, pl),
// exactly as mrf::select_labels does; the table gives how often each criterion
// picks the true C.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numbers>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include <mrf/energy.hpp>
#include <mrf/error.hpp>
#include <mrf/optimize.hpp>
#include <mrf/label.hpp>
#include <mrf/marginals.hpp>
#include <mrf/random.hpp>
#include <mrf/regions.hpp>
#include <mrf/select_labels.hpp>
#include <mrf/mesh/generate.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/vertex_sites.hpp>

#include "bench_support.hpp"

namespace {

using meshmrf_bench::median;
using meshmrf_bench::Normal;

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

/// The one-to-one matching of labels to true labels (labels may have up to C
/// values, the truth too) under which most sites agree: entry l is the true
/// label that label l stands for.
std::vector<int> best_matching(const mrf::Labelling& labels, const mrf::Labelling& truth, int C) {
  std::vector<std::size_t> confusion(static_cast<std::size_t>(C * C), 0);
  for (std::size_t s = 0; s < labels.size(); ++s) ++confusion[static_cast<std::size_t>(labels[s] * C + truth[s])];
  std::vector<int> perm(static_cast<std::size_t>(C)), best_perm;
  std::iota(perm.begin(), perm.end(), 0);
  std::size_t best = 0;
  do {
    std::size_t agree = 0;
    for (int l = 0; l < C; ++l) agree += confusion[static_cast<std::size_t>(l * C + perm[static_cast<std::size_t>(l)])];
    if (best_perm.empty() || agree > best) best = agree, best_perm = perm;
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best_perm;
}

/// Fraction of sites correctly labelled under the best one-to-one matching.
double best_matching_accuracy(const mrf::Labelling& labels, const mrf::Labelling& truth, int C) {
  const std::vector<int> perm = best_matching(labels, truth, C);
  std::size_t agree = 0;
  for (std::size_t s = 0; s < labels.size(); ++s) agree += perm[labels[s]] == truth[s];
  return static_cast<double>(agree) / static_cast<double>(labels.size());
}

struct Strategy {
  const char* name;
  mrf::Estimation estimation;
  int optimizer;  // 0 anneal, 1 anneal + polish, 2 exact / expansion
  int smoothing = 0;  // LabelOptions::smoothing_passes
  bool ice_prior = true;  // LabelOptions::ice_reestimate_prior
  int spatial_iterations = 1;  // LabelOptions::spatial_iterations
  bool old_auto = false;  // em for C <= 2, paper above
};

struct Outcome {
  double acc = 0, region_ratio = 0, gap = std::nan("");
  bool failed = false;
};

// The command line's default (`meshmrf label MESH -k C`): keep in step with cli/common.hpp.
constexpr const char* default_strategy = "auto/cut";  // Estimation::automatic = spatial

mrf::LabelOptions options_for(const Strategy& st, int C, std::uint64_t seed) {
  mrf::LabelOptions o;
  o.labels = C;
  o.seed = seed;
  o.estimation.strategy = st.estimation;
  o.optimizer.schedule.threads = 1;
  o.optimizer.polish = st.optimizer == 1;
  o.optimizer.method = st.optimizer < 2 ? mrf::Optimizer::anneal : mrf::Optimizer::automatic;
  if (st.smoothing > 0) o.smoothing_passes = st.smoothing;
  o.estimation.ice_reestimate_prior = st.ice_prior;
  o.estimation.spatial_iterations = st.spatial_iterations;
  if (st.old_auto) o.estimation.strategy = C <= 2 ? mrf::Estimation::em : mrf::Estimation::paper;
  return o;
}

struct Case {
  std::string mesh;
  int C, d;
  bool unbalanced;
  double snr;
};


// The MPM study (--mpm). A sampler setting: the sweeps counted, and whether
// the β, β₂ of the labelling's model are divided by its beta_scale (the
// spatial estimate before the island bound raised it) for the sampling, as
// label() does (LabelOptions::marginal_beta_unscaled), or kept raised.
struct SamplerVariant {
  const char* name;
  int samples;
  bool unscaled;
};

// Sites by bin of confidence [edges[i], edges[i + 1]) (the last bin closed),
// and how many of them are labelled right.
struct Calibration {
  static constexpr std::array<double, 9> edges{0.0, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99, 1.0};
  std::array<std::size_t, 8> sites{}, right{};
  void add(double c, bool ok) {
    std::size_t b = 0;
    while (b + 1 < sites.size() && c >= edges[b + 1]) ++b;
    ++sites[b];
    right[b] += ok;
  }
  // Sites at or above `lo` (a bin edge) and the fraction of them right.
  std::pair<std::size_t, double> at_least(double lo) const {
    std::size_t n = 0, r = 0;
    for (std::size_t b = 0; b < sites.size(); ++b)
      if (edges[b] >= lo) n += sites[b], r += right[b];
    return {n, n ? static_cast<double>(r) / static_cast<double>(n) : std::nan("")};
  }
  std::size_t total() const { return std::accumulate(sites.begin(), sites.end(), std::size_t{0}); }
};

void print_calibration(const char* title, const Calibration& c) {
  std::printf("\n%s\n%-12s %10s %8s %9s\n", title, "confidence", "sites", "share", "accuracy");
  const double total = static_cast<double>(c.total());
  for (std::size_t b = 0; b < c.sites.size(); ++b) {
    char bin[32];
    std::snprintf(bin, sizeof bin, "[%.2f, %.2f%c", Calibration::edges[b], Calibration::edges[b + 1],
                  b + 1 == c.sites.size() ? ']' : ')');
    std::printf("%-12s %10zu %8.4f %9.4f\n", bin, c.sites[b], static_cast<double>(c.sites[b]) / total,
                c.sites[b] ? static_cast<double>(c.right[b]) / static_cast<double>(c.sites[b]) : std::nan(""));
  }
  const auto [n, acc] = c.at_least(0.9);
  std::printf("%-12s %10zu %8.4f %9.4f  (goal: >= 0.99 right)\n", ">= 0.90", n, static_cast<double>(n) / total, acc);
}

template <class GraphOf, class Plant>
int mpm_study(const std::vector<Case>& cases, GraphOf graph_of, Plant planted, bool print_cases, bool oracle) {
  const std::vector<SamplerVariant> variants = {
      {"mpm", mrf::MarginalOptions{}.samples, true},  // what label() samples
      {"mpm/1000", 1000, true},
      {"mpm/raised", mrf::MarginalOptions{}.samples, false}};
  const std::size_t V = variants.size();
  const Strategy st{default_strategy, mrf::Estimation::automatic, 2};
  struct Row {
    std::size_t k;
    double map_acc;
    std::vector<double> acc;
    // With --oracle: the accuracy of the MAP and of the MPM labelling of the
    // true model at its best β.
    double oracle_map = 0.0, oracle_mpm = 0.0;
  };
  std::vector<Row> rows;
  std::vector<Calibration> mpm_cal(V), map_cal(V);
  std::vector<double> sample_seconds(V, 0.0);
  double label_seconds = 0.0;
  const double t_start = now();
  if (print_cases) {
    std::printf("%-14s %2s %2s %-5s %4s %7s", "mesh", "C", "d", "sizes", "snr", "MAP");
    for (const SamplerVariant& v : variants) std::printf(" %13s", v.name);
    std::printf("\n");
  }
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& cs = cases[k];
    if (cs.snr > 1.2) continue;
    const auto plant = planted(k);
    const mrf::SiteGraph& graph = graph_of(k);
    const std::size_t n = graph.size();
    mrf::LabelOptions o = options_for(st, cs.C, k);
    o.confidence = true;
    double t0 = now();
    const mrf::LabelResult r = mrf::label(graph, plant.y, o);
    label_seconds += now() - t0 - r.seconds.marginals;
    Row row{k, best_matching_accuracy(r.labels, plant.truth, cs.C), {}};
    const std::vector<int> map_perm = best_matching(r.labels, plant.truth, cs.C);
    for (std::size_t vi = 0; vi < V; ++vi) {
      const SamplerVariant& v = variants[vi];
      mrf::Marginals m;
      if (v.unscaled == o.marginal_beta_unscaled && v.samples == o.marginals.samples) {
        m = r.marginals;  // what label() sampled
        sample_seconds[vi] += r.seconds.marginals;
      } else {
        t0 = now();
        mrf::Model model = r.model;  // the MAP labelling's, with the raised β
        if (v.unscaled) model.beta /= r.beta_scale, model.beta2 /= r.beta_scale;
        const mrf::Energy e(graph, model, plant.y);
        mrf::MarginalOptions mo = o.marginals;
        mo.samples = v.samples;
        mo.seed = mrf::mix64(k ^ 0x6d617267696eULL);
        mo.threads = 1;
        m = mrf::estimate_marginals(e, r.labels, mo);
        sample_seconds[vi] += now() - t0;
      }
      const mrf::Labelling decided = mrf::mpm_labels(m);
      const std::vector<int> perm = best_matching(decided, plant.truth, cs.C);
      const std::vector<double> confidence = mrf::label_confidence(m, decided),
                                map_confidence = mrf::label_confidence(m, r.labels);
      std::size_t right = 0;
      for (std::size_t s = 0; s < n; ++s) {
        const bool ok = perm[decided[s]] == plant.truth[s];
        right += ok;
        mpm_cal[vi].add(confidence[s], ok);
        map_cal[vi].add(map_confidence[s], map_perm[r.labels[s]] == plant.truth[s]);
      }
      row.acc.push_back(static_cast<double>(right) / static_cast<double>(n));
    }
    if (oracle) {
      // The true Gaussians and equal α, for each β of a grid: the MAP labelling
      // (a minimum started from the truth) and the MPM labelling of its
      // marginals; each keeps its best β for the case, as the main table's
      // oracle does, so both are ceilings no estimate of β can pass.
      mrf::Model model;
      for (int l = 0; l < cs.C; ++l) {
        model.alpha.push_back(1.0);
        model.gaussians.push_back({plant.mu.row(l).transpose(), Eigen::MatrixXd::Identity(cs.d, cs.d)});
      }
      for (const double beta : {0.1, 0.15, 0.2, 0.3, 0.5, 0.8}) {
        model.beta = beta;
        const mrf::Energy e(graph, model, plant.y);
        mrf::OptimizeOptions oo;
        oo.method = mrf::Optimizer::automatic;
        oo.schedule.threads = 1;
        const mrf::OptimizeResult map = mrf::optimize(e, plant.truth, mrf::resolve_optimizer(e, oo));
        row.oracle_map = std::max(row.oracle_map, best_matching_accuracy(map.labels, plant.truth, cs.C));
        mrf::MarginalOptions mo = o.marginals;
        mo.seed = mrf::mix64(k ^ 0x6f7261636c65ULL);
        mo.threads = 1;
        const mrf::Labelling mpm = mrf::mpm_labels(mrf::estimate_marginals(e, map.labels, mo));
        row.oracle_mpm = std::max(row.oracle_mpm, best_matching_accuracy(mpm, plant.truth, cs.C));
      }
    }
    if (print_cases) {
      std::printf("%-14s %2d %2d %-5s %4.1f %7.4f", cs.mesh.c_str(), cs.C, cs.d, cs.unbalanced ? "4:1" : "equal", cs.snr,
                  row.map_acc);
      for (double a : row.acc) std::printf(" %13.4f", a);
      if (oracle) std::printf(" oracle %7.4f %7.4f", row.oracle_map, row.oracle_mpm);
      std::printf("\n");
    }
    rows.push_back(std::move(row));
  }

  // Median accuracy by group, MAP against each variant's MPM.
  auto table = [&](const char* title, auto key_of) {
    std::map<std::string, std::vector<const Row*>> groups;
    for (const Row& row : rows) groups[key_of(cases[row.k])].push_back(&row);
    std::printf("\nmedian accuracy by %s\n%-16s %5s %8s", title, title, "cases", "MAP");
    for (const SamplerVariant& v : variants) std::printf(" %13s", v.name);
    if (oracle) std::printf(" %10s %10s", "oracle MAP", "oracle MPM");
    std::printf("\n");
    for (const auto& [key, members] : groups) {
      std::vector<double> map, oracle_map, oracle_mpm;
      std::vector<std::vector<double>> acc(V);
      for (const Row* row : members) {
        map.push_back(row->map_acc);
        oracle_map.push_back(row->oracle_map), oracle_mpm.push_back(row->oracle_mpm);
        for (std::size_t vi = 0; vi < V; ++vi) acc[vi].push_back(row->acc[vi]);
      }
      std::printf("%-16s %5zu %8.4f", key.c_str(), members.size(), median(map));
      for (std::size_t vi = 0; vi < V; ++vi) std::printf(" %13.4f", median(acc[vi]));
      if (oracle) std::printf(" %10.4f %10.4f", median(oracle_map), median(oracle_mpm));
      std::printf("\n");
    }
  };
  auto snr_name = [](double snr) {
    char b[16];
    std::snprintf(b, sizeof b, "%.1f", snr);
    return std::string(b);
  };
  table("dmu/sigma", [&](const Case& c) { return snr_name(c.snr); });
  table("dmu/sigma,sizes", [&](const Case& c) { return snr_name(c.snr) + " " + (c.unbalanced ? "4:1" : "equal"); });
  table("dmu/sigma,d", [&](const Case& c) { return snr_name(c.snr) + " d=" + std::to_string(c.d); });
  table("C", [&](const Case& c) { return std::to_string(c.C); });
  std::printf("goals (median accuracy of mpm): >= 0.96 at dmu/sigma 0.8, >= 0.975 at 1.0, >= 0.98 at 1.2\n");

  for (std::size_t vi = 0; vi < V; ++vi) {
    const std::string a = std::string("calibration of ") + variants[vi].name +
                          ": the MPM labels' confidence (the largest marginal) against the fraction right";
    print_calibration(a.c_str(), mpm_cal[vi]);
    const std::string b = std::string("calibration of ") + variants[vi].name +
                          ": the MAP labels' confidence (their marginal) against the fraction right";
    print_calibration(b.c_str(), map_cal[vi]);
  }
  std::printf("\n%zu cases in %.1f s (1 thread): labelling %.1f s; sampling", rows.size(), now() - t_start,
              label_seconds);
  for (std::size_t vi = 0; vi < V; ++vi) std::printf(" %s %.1f s", variants[vi].name, sample_seconds[vi]);
  std::printf("\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  bool print_cases = false, run_auto = true, oracle = false, mpm = false;
  int subdivide = 0;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--cases") == 0) print_cases = true;
    else if (std::strcmp(argv[i], "--no-auto") == 0) run_auto = false;
    else if (std::strcmp(argv[i], "--oracle") == 0) oracle = true;
    else if (std::strcmp(argv[i], "--mpm") == 0) mpm = true;
    else if (std::strcmp(argv[i], "--only") == 0 && i + 1 < argc) only = argv[++i];
    else if (std::strcmp(argv[i], "--subdivide") == 0 && i + 1 < argc) subdivide = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr,
                   "usage: bench_planted_suite [--cases] [--only SUBSTRING] [--no-auto] [--oracle] [--subdivide L] "
                   "[--mpm]\n");
      return 2;
    }
  }
  const std::string dir = MESHMRF_DATA_DIR;
  const std::vector<std::string> mesh_names = {"elephant.off", "dino.off", "lion-head.off"};
  std::vector<Strategy> strategies;
  for (const Strategy& st : std::vector<Strategy>{
           {"paper/anneal", mrf::Estimation::paper, 0}, {"paper/anneal+polish", mrf::Estimation::paper, 1},
           {"paper/cut", mrf::Estimation::paper, 2},    {"ice/anneal", mrf::Estimation::ice, 0},
           {"ice/anneal+polish", mrf::Estimation::ice, 1}, {"ice/cut", mrf::Estimation::ice, 2},
           {"em/anneal", mrf::Estimation::em, 0},       {"em/anneal+polish", mrf::Estimation::em, 1},
           {"em/cut", mrf::Estimation::em, 2},
           {"auto/cut", mrf::Estimation::automatic, 2},
           {"iceG/cut", mrf::Estimation::ice, 2, 0, false},
           {"s2/paper/cut", mrf::Estimation::paper, 2, 2},
           {"spatial/cut", mrf::Estimation::spatial, 2},
           {"spatial/anneal", mrf::Estimation::spatial, 0},
           {"spatial3/cut", mrf::Estimation::spatial, 2, 0, true, 3},
           {"old-auto/cut", mrf::Estimation::automatic, 2, 0, true, 1, true}})
    if (only.empty() || std::string(st.name).find(only) != std::string::npos ||
        std::string(st.name) == default_strategy)
      strategies.push_back(st);
  const std::size_t S = strategies.size();
  std::size_t default_index = 0;
  for (std::size_t si = 0; si < S; ++si)
    if (std::string(strategies[si].name) == default_strategy) default_index = si;

  std::vector<Case> cases;
  for (const std::string& m : mesh_names)
    for (int C = 2; C <= 5; ++C)
      for (bool unbalanced : {false, true}) {
        for (double snr : {0.8, 1.0, 1.2, 2.0}) cases.push_back({m, C, 1, unbalanced, snr});
        for (int d : {2, 3})
          for (double snr : {1.0, 2.0}) cases.push_back({m, C, d, unbalanced, snr});
      }

  struct Loaded {
    mrf::mesh::MeshInput in;
    mrf::SiteGraph graph;
    std::vector<std::size_t> order;  // sites by coordinate on the longest axis
  };
  std::map<std::string, Loaded> loaded;
  for (const std::string& m : mesh_names) {
    Loaded L{mrf::mesh::read_mesh(dir + "/" + m), {}, {}};
    if (subdivide > 0) L.in.mesh = mrf::mesh::loop_subdivide(L.in.mesh, subdivide);
    std::printf("%s%s: %zu vertices\n", m.c_str(), subdivide > 0 ? (", Loop x" + std::to_string(subdivide)).c_str() : "",
                static_cast<std::size_t>(L.in.mesh.number_of_vertices()));
    L.graph = mrf::mesh::vertex_site_graph(L.in.mesh);
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    std::vector<std::array<double, 3>> p;
    for (auto v : L.in.mesh.vertices()) {
      const auto& q = L.in.mesh.point(v);
      p.push_back({q.x(), q.y(), q.z()});
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p.back()[k]), hi[k] = std::max(hi[k], p.back()[k]);
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    L.order.resize(p.size());
    std::iota(L.order.begin(), L.order.end(), std::size_t{0});
    std::stable_sort(L.order.begin(), L.order.end(), [&](std::size_t a, std::size_t b) { return p[a][axis] < p[b][axis]; });
    loaded.emplace(m, std::move(L));
  }

  // Case k's truth, the means of its labels and its observations.
  struct Planted {
    mrf::Labelling truth;
    Eigen::MatrixXd mu, y;
  };
  auto planted = [&](std::size_t k) {
    const Case& cs = cases[k];
    const Loaded& L = loaded.at(cs.mesh);
    const std::size_t n = L.graph.size();
    // Truth: slabs with the requested proportions.
    std::vector<double> w(static_cast<std::size_t>(cs.C), 1.0);
    if (cs.unbalanced)
      for (int l = 0; l < cs.C; ++l) w[static_cast<std::size_t>(l)] = 4.0 - 3.0 * l / (cs.C - 1);
    const double wsum = std::accumulate(w.begin(), w.end(), 0.0);
    mrf::Labelling truth(n);
    double acc_w = 0;
    std::size_t start = 0;
    for (int l = 0; l < cs.C; ++l) {
      acc_w += w[static_cast<std::size_t>(l)];
      const std::size_t end = l == cs.C - 1 ? n : static_cast<std::size_t>(std::llround(acc_w / wsum * n));
      for (std::size_t i = start; i < end; ++i) truth[L.order[i]] = static_cast<mrf::Label>(l);
      start = end;
    }
    // Attribute.
    Eigen::MatrixXd mu(cs.C, cs.d);
    mu.setZero();
    const double radius = cs.snr / (2.0 * std::sin(std::numbers::pi / cs.C));
    for (int l = 0; l < cs.C; ++l) {
      if (cs.d == 1) {
        mu(l, 0) = l * cs.snr;
      } else {
        const double a = 2.0 * std::numbers::pi * l / cs.C;
        mu(l, 0) = radius * std::cos(a);
        mu(l, 1) = radius * std::sin(a);
      }
    }
    Normal normal(1000 + k);
    Eigen::MatrixXd y(static_cast<Eigen::Index>(n), cs.d);
    for (std::size_t s = 0; s < n; ++s)
      for (int j = 0; j < cs.d; ++j) y(static_cast<Eigen::Index>(s), j) = mu(truth[s], j) + normal();

    return Planted{std::move(truth), std::move(mu), std::move(y)};
  };
  if (mpm)
    return mpm_study(
        cases, [&](std::size_t k) -> const mrf::SiteGraph& { return loaded.at(cases[k].mesh).graph; }, planted,
        print_cases, oracle);

  std::vector<std::vector<Outcome>> results(cases.size(), std::vector<Outcome>(S));
  // Oracle: the cut with the true Gaussians and equal alpha, per beta (minimum
  // started from the truth). Last entry (-1): alpha and beta by MPL on the truth.
  const std::vector<double> oracle_betas = {0.1, 0.15, 0.2, 0.3, 0.5, 0.8, -1.0};
  std::vector<std::vector<Outcome>> oracle_results(cases.size(), std::vector<Outcome>(oracle_betas.size()));
  std::vector<double> strategy_seconds(S, 0.0);
  // Automatic C, per case: the C chosen by each criterion and its accuracy.
  const std::vector<mrf::LabelCriterion> criteria = {mrf::LabelCriterion::bic, mrf::LabelCriterion::icl,
                                                     mrf::LabelCriterion::pl};
  constexpr int k_lo = 2, k_hi = 8;
  std::vector<std::vector<int>> chosen(cases.size(), std::vector<int>(criteria.size(), 0));
  std::vector<std::vector<double>> chosen_acc(cases.size(), std::vector<double>(criteria.size(), 0.0));
  double auto_seconds = 0.0;
  const double t_start = now();
  if (print_cases)
    std::printf("%-14s %2s %2s %-5s %4s %6s | acc per strategy (regions/true) | auto C (bic, icl, pl)\n", "mesh", "C",
                "d", "sizes", "snr", "true_R");
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& cs = cases[k];
    const Loaded& L = loaded.at(cs.mesh);
    const Planted plant = planted(k);
    const mrf::Labelling& truth = plant.truth;
    const Eigen::MatrixXd &mu = plant.mu, &y = plant.y;
    const double true_regions = static_cast<double>(mrf::find_regions(L.graph, truth).count());

    if (oracle) {
      mrf::Model m;
      for (int l = 0; l < cs.C; ++l) {
        m.alpha.push_back(1.0);
        m.gaussians.push_back({mu.row(l).transpose(), Eigen::MatrixXd::Identity(cs.d, cs.d)});
      }
      for (std::size_t bi = 0; bi < oracle_betas.size(); ++bi) {
        m.beta = oracle_betas[bi];
        if (m.beta < 0) {
          const mrf::PriorEstimate pe = mrf::estimate_prior_mpl(L.graph, truth, cs.C);
          m.beta = pe.beta, m.alpha = pe.alpha;
          if (print_cases) {
            std::printf("oracle MPL beta %.3f alpha", m.beta);
            for (double a : m.alpha) std::printf(" %.3f", a);
            std::printf("\n");
          }
        }
        const mrf::Energy e(L.graph, m, y);
        mrf::OptimizeOptions oo;
        oo.method = mrf::Optimizer::automatic;
        oo.schedule.threads = 1;
        const mrf::OptimizeResult r = mrf::optimize(e, truth, mrf::resolve_optimizer(e, oo));
        oracle_results[k][bi].acc = best_matching_accuracy(r.labels, truth, cs.C);
        oracle_results[k][bi].region_ratio = static_cast<double>(mrf::find_regions(L.graph, r.labels).count()) / true_regions;
      }
    }
    for (std::size_t si = 0; si < S; ++si) {
      mrf::LabelOptions o = options_for(strategies[si], cs.C, k);
      o.certify = cs.C == 2;
      Outcome& out = results[k][si];
      const double t0 = now();
      try {
        const mrf::LabelResult r = mrf::label(L.graph, y, o);
        strategy_seconds[si] += now() - t0 - r.seconds.certify;
        out.acc = best_matching_accuracy(r.labels, truth, cs.C);
        out.region_ratio = static_cast<double>(mrf::find_regions(L.graph, r.labels).count()) / true_regions;
        if (r.gap) out.gap = *r.gap;
      } catch (const mrf::Error&) {
        out.failed = true;
      }
    }
    if (run_auto) {
      // What select_labels does, scoring each labelling by every criterion.
      const double t0 = now();
      std::vector<double> best(criteria.size(), 0.0);
      for (int C = k_lo; C <= k_hi; ++C) {
        const mrf::LabelResult r = mrf::label(L.graph, y, options_for(strategies[default_index], C, k));
        for (std::size_t ci = 0; ci < criteria.size(); ++ci) {
          const mrf::LabelScore sc = mrf::score_labelling(L.graph, y, r.labels, C, criteria[ci]);
          const double score = sc.score;
          // As select_labels: a labelling with empty labels does not compete (the
          // C = 2 labelling of every case uses both labels here).
          if (sc.labels_used < C) continue;
          if (chosen[k][ci] == 0 || score < best[ci]) {
            best[ci] = score;
            chosen[k][ci] = C;
            chosen_acc[k][ci] = best_matching_accuracy(r.labels, truth, std::max(C, cs.C));
          }
        }
      }
      auto_seconds += now() - t0;
    }
    if (print_cases) {
      std::printf("%-14s %2d %2d %-5s %4.1f %6.0f |", cs.mesh.c_str(), cs.C, cs.d, cs.unbalanced ? "4:1" : "equal",
                  cs.snr, true_regions);
      for (const Outcome& o : results[k])
        if (o.failed)
          std::printf("   failed      ");
        else
          std::printf(" %.3f (%5.1f)", o.acc, o.region_ratio);
      if (run_auto) std::printf(" | %d %d %d", chosen[k][0], chosen[k][1], chosen[k][2]);
      std::printf("\n");
    }
  }
  const double elapsed = now() - t_start;

  // Summaries by factor.
  auto summary = [&](const char* title, auto key_of) {
    std::map<std::string, std::vector<std::size_t>> groups;
    for (std::size_t k = 0; k < cases.size(); ++k) groups[key_of(cases[k])].push_back(k);
    std::printf("\nmedian accuracy [median regions/true] by %s\n%-14s %5s", title, title, "cases");
    for (const Strategy& st : strategies) std::printf(" %18s", st.name);
    std::printf("\n");
    for (const auto& [key, ks] : groups) {
      std::printf("%-14s %5zu", key.c_str(), ks.size());
      for (std::size_t si = 0; si < S; ++si) {
        std::vector<double> acc, ratio;
        std::size_t failed = 0;
        for (std::size_t k : ks) {
          if (results[k][si].failed) {
            ++failed;
            continue;
          }
          acc.push_back(results[k][si].acc);
          ratio.push_back(results[k][si].region_ratio);
        }
        char cell[64];
        std::snprintf(cell, sizeof cell, "%.3f [%5.1f]%s", median(acc), median(ratio), failed ? "*" : "");
        std::printf(" %18s", cell);
      }
      std::printf("\n");
    }
  };
  auto fmt = [](double v) {
    char b[16];
    std::snprintf(b, sizeof b, "%.1f", v);
    return std::string(b);
  };
  summary("all", [](const Case&) { return std::string("all"); });
  summary("mesh", [](const Case& c) { return c.mesh; });
  summary("C", [](const Case& c) { return std::to_string(c.C); });
  summary("sizes", [](const Case& c) { return std::string(c.unbalanced ? "4:1" : "equal"); });
  summary("dmu/sigma", [&](const Case& c) { return fmt(c.snr) + (c.d == 1 ? " d=1" : " d>1"); });
  summary("d", [](const Case& c) { return std::to_string(c.d); });

  // Worst cases per strategy, the energy gap where C = 2, and the time.
  std::printf("\nper strategy: min / 10th-percentile accuracy over all cases; C = 2 energy gap median / max; "
              "failures; labelling time over all cases (certify excluded)\n");
  for (std::size_t si = 0; si < S; ++si) {
    std::vector<double> acc, gap;
    std::size_t failed = 0;
    for (std::size_t k = 0; k < cases.size(); ++k) {
      if (results[k][si].failed) {
        ++failed;
        continue;
      }
      acc.push_back(results[k][si].acc);
      if (!std::isnan(results[k][si].gap)) gap.push_back(results[k][si].gap);
    }
    std::sort(acc.begin(), acc.end());
    std::printf("%-20s acc min %.3f p10 %.3f | gap med %.4f%% max %.4f%% (%zu C=2 runs) | failed %zu | %6.2f s\n",
                strategies[si].name, acc.empty() ? 0.0 : acc.front(), acc.empty() ? 0.0 : acc[acc.size() / 10],
                100 * median(gap), gap.empty() ? 0.0 : 100 * *std::max_element(gap.begin(), gap.end()), gap.size(),
                failed, strategy_seconds[si]);
  }

  // The goal groups (Δμ/σ × region sizes), in print order, and
  // the accuracies and region ratios of a group's cases; outcome(k) gives
  // case k's Outcome, or nothing to leave the case out.
  struct GoalGroup {
    double snr;
    bool unbalanced;
  };
  std::vector<GoalGroup> goal_groups;
  for (double snr : {0.8, 1.0, 1.2, 2.0})
    for (bool unbalanced : {false, true}) goal_groups.push_back({snr, unbalanced});
  auto group_values = [&](const GoalGroup& g, auto&& outcome) {
    std::pair<std::vector<double>, std::vector<double>> v;  // (accuracies, region ratios)
    for (std::size_t k = 0; k < cases.size(); ++k)
      if (cases[k].snr == g.snr && cases[k].unbalanced == g.unbalanced)
        if (const std::optional<Outcome> o = outcome(k)) v.first.push_back(o->acc), v.second.push_back(o->region_ratio);
    return v;
  };
  auto of_strategy = [&](std::size_t si) {
    return [&, si](std::size_t k) { return results[k][si].failed ? std::nullopt : std::optional<Outcome>(results[k][si]); };
  };
  auto print_group_header = [&](const char* first, int width) {
    std::printf("%-*s", width, first);
    for (const GoalGroup& g : goal_groups) std::printf(" %5.1f %-5s  ", g.snr, g.unbalanced ? "4:1" : "equal");
    std::printf("\n");
  };

  // The accuracy goals of the default strategy.
  std::printf("\ngoals for the default strategy %s: median accuracy >= 0.98 for dmu/sigma >= 1, >= 0.95 at 0.8; "
              "median regions/true <= 2\n%-10s %-6s %5s %9s %9s %13s  %s\n",
              default_strategy, "dmu/sigma", "sizes", "cases", "accuracy", "acc p10", "regions/true", "goal");
  for (const GoalGroup& g : goal_groups) {
    const auto [acc, ratio] = group_values(g, of_strategy(default_index));
    std::vector<double> sorted = acc;
    std::sort(sorted.begin(), sorted.end());
    const double target = g.snr < 1.0 ? 0.95 : 0.98;
    const bool met = median(acc) >= target && median(ratio) <= 2.0;
    std::printf("%-10.1f %-6s %5zu %9.3f %9.3f %13.2f  %s\n", g.snr, g.unbalanced ? "4:1" : "equal", acc.size(),
                median(acc), sorted.empty() ? 0.0 : sorted[sorted.size() / 10], median(ratio), met ? "met" : "MISSED");
  }

  // The same goal groups for every strategy (median accuracy / median regions/true).
  std::printf("\ngoal groups, every strategy: median accuracy / median regions/true\n");
  print_group_header("strategy", 20);
  for (std::size_t si = 0; si < S; ++si) {
    std::printf("%-20s", strategies[si].name);
    for (const GoalGroup& g : goal_groups) {
      const auto [acc, ratio] = group_values(g, of_strategy(si));
      std::printf(" %.3f/%-5.1f", median(acc), median(ratio));
    }
    std::printf("\n");
  }

  if (oracle) {
    std::printf("\noracle (true Gaussians, equal alpha, minimum by cut started from the truth; last beta row: alpha and beta by MPL on the truth; best/case: the best beta of the grid for each case): median accuracy / regions\n");
    print_group_header("beta", 10);
    for (std::size_t bi = 0; bi < oracle_betas.size(); ++bi) {
      std::printf("%-10.2f", oracle_betas[bi]);
      for (const GoalGroup& g : goal_groups) {
        const auto [acc, ratio] =
            group_values(g, [&](std::size_t k) { return std::optional<Outcome>(oracle_results[k][bi]); });
        std::printf(" %.3f/%-5.1f", median(acc), median(ratio));
      }
      std::printf("\n");
    }
    std::printf("%-10s", "best/case");
    for (const GoalGroup& g : goal_groups) {
      const auto values = group_values(g, [&](std::size_t k) {
        Outcome best;
        for (std::size_t bi = 0; bi + 1 < oracle_betas.size(); ++bi) best.acc = std::max(best.acc, oracle_results[k][bi].acc);
        return std::optional<Outcome>(best);
      });
      std::printf(" %.3f      ", median(values.first));
    }
    std::printf("\n");
  }

  if (run_auto) {
    std::printf("\nautomatic C (%s, C = %d..%d): fraction of cases where the criterion picks the true C; "
                "[median accuracy of the chosen labelling]\n%-16s %5s", default_strategy, k_lo, k_hi, "group",
                "cases");
    for (mrf::LabelCriterion c : criteria) std::printf(" %16s", std::string(mrf::to_string(c)).c_str());
    std::printf("\n");
    auto auto_row = [&](const std::string& name, auto in_group) {
      std::vector<std::size_t> ks;
      for (std::size_t k = 0; k < cases.size(); ++k)
        if (in_group(cases[k])) ks.push_back(k);
      std::printf("%-16s %5zu", name.c_str(), ks.size());
      for (std::size_t ci = 0; ci < criteria.size(); ++ci) {
        std::size_t right = 0;
        std::vector<double> acc;
        for (std::size_t k : ks) right += chosen[k][ci] == cases[k].C, acc.push_back(chosen_acc[k][ci]);
        char cell[48];
        std::snprintf(cell, sizeof cell, "%.2f [%.3f]", ks.empty() ? 0.0 : static_cast<double>(right) / ks.size(),
                      median(acc));
        std::printf(" %16s", cell);
      }
      std::printf("\n");
    };
    auto_row("all", [](const Case&) { return true; });
    auto_row("dmu/sigma >= 1.2", [](const Case& c) { return c.snr >= 1.2; });
    for (double snr : {0.8, 1.0, 1.2, 2.0})
      auto_row("dmu/sigma " + fmt(snr), [snr](const Case& c) { return c.snr == snr; });
    for (int C = 2; C <= 5; ++C)
      auto_row("C " + std::to_string(C) + ", >= 1.2", [C](const Case& c) { return c.C == C && c.snr >= 1.2; });
    auto_row("4:1, >= 1.2", [](const Case& c) { return c.unbalanced && c.snr >= 1.2; });
    auto_row("equal, >= 1.2", [](const Case& c) { return !c.unbalanced && c.snr >= 1.2; });
    // How far off the misses are.
    for (std::size_t ci = 0; ci < criteria.size(); ++ci) {
      std::map<int, std::size_t> off;
      for (std::size_t k = 0; k < cases.size(); ++k)
        if (cases[k].snr >= 1.2) ++off[chosen[k][ci] - cases[k].C];
      std::printf("%s, dmu/sigma >= 1.2, chosen - true C:", std::string(mrf::to_string(criteria[ci])).c_str());
      for (const auto& [dc, count] : off) std::printf(" %+d: %zu", dc, count);
      std::printf("\n");
    }
    std::printf("automatic C: %.1f s for %zu cases x %d values of C\n", auto_seconds, cases.size(), k_hi - k_lo + 1);
  }
  std::printf("\n%zu cases x %zu strategies in %.1f s (1 thread)\n", cases.size(), S, elapsed);
  return 0;
}
