// SPDX-License-Identifier: GPL-3.0-or-later
// Certificates for C > 2 on planted cases of the demo meshes (docs/benchmarks.md).
//
//   bench_certify [--cases] [--repeat R]
//     --cases   also prints one line per case
//     --repeat  times every run R times and keeps the fastest (default 1)
//
// Cases: meshes elephant.off, dino.off, lion-head.off (vertex sites) × C ∈
// {3, 4, 5} × region sizes {balanced, unbalanced 4:1} × Δμ/σ ∈ {1, 1.2, 1.5}:
// 54 cases, scalar attribute, one seed each (the case number). Truth and
// attribute as bench_planted_suite: C slabs along the longest bounding-box
// axis, y = l·Δμ + N(0, 1).
//
// Per case: `mrf::label` with the default options (one thread) and the same
// with certify = true: the final energy U, the TRW-S bound L, gap = (U − L)/|U|,
// gap per site = (U − L)/n, the iterations of certify's TRW-S run, the time of the default run and of the certified
// one (their ratio; the goal is ≤ 3×), whether the labels are the same; and
// `--optimizer trws` as the optimizer: its energy relative to the default's
// and its time.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include <mrf/label.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/vertex_sites.hpp>

#include "bench_support.hpp"

namespace {

using meshmrf_bench::median;
using meshmrf_bench::Normal;

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

struct Timed {
  mrf::LabelResult result;
  double seconds = 0;
};

// The fastest of `repeat` runs (every run gives the same result).
Timed timed_label(const mrf::SiteGraph& g, const Eigen::MatrixXd& y, const mrf::LabelOptions& o, int repeat) {
  Timed t;
  t.seconds = 1e300;
  for (int i = 0; i < repeat; ++i) {
    const double t0 = now();
    t.result = mrf::label(g, y, o);
    t.seconds = std::min(t.seconds, now() - t0);
  }
  return t;
}

double max_of(const std::vector<double>& v) { return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end()); }

}  // namespace

int main(int argc, char** argv) {
  bool print_cases = false;
  int repeat = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--cases") == 0) print_cases = true;
    else if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: bench_certify [--cases] [--repeat R]\n");
      return 2;
    }
  }
  const std::string dir = MESHMRF_DATA_DIR;
  std::vector<double> iterations, gaps, per_site, ratios, trws_excess, trws_ratios, default_s, certify_s;
  std::size_t cases = 0, met = 0, same_labels = 0, certifier_below = 0;
  if (print_cases)
    std::printf("%-14s %2s %-5s %4s %14s %14s %9s %9s %4s %8s %8s %6s %10s %6s\n", "mesh", "C", "sizes", "snr",
                "U_final", "bound", "gap", "gap/site", "iter", "t_def", "t_cert", "ratio", "trws-U/|U|", "t_trws");
  std::uint64_t case_number = 0;
  for (const char* name : {"elephant.off", "dino.off", "lion-head.off"}) {
    const mrf::mesh::MeshInput in = mrf::mesh::read_mesh(dir + "/" + name);
    const mrf::SiteGraph graph = mrf::mesh::vertex_site_graph(in.mesh);
    const std::size_t n = graph.size();
    std::vector<std::array<double, 3>> p;
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (auto v : in.mesh.vertices()) {
      const auto& q = in.mesh.point(v);
      p.push_back({q.x(), q.y(), q.z()});
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p.back()[k]), hi[k] = std::max(hi[k], p.back()[k]);
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a][axis] < p[b][axis]; });

    for (int C = 3; C <= 5; ++C)
      for (bool unbalanced : {false, true})
        for (double snr : {1.0, 1.2, 1.5}) {
          const std::uint64_t seed = case_number++;
          std::vector<double> w(static_cast<std::size_t>(C), 1.0);
          if (unbalanced)
            for (int l = 0; l < C; ++l) w[static_cast<std::size_t>(l)] = 4.0 - 3.0 * l / (C - 1);
          const double wsum = std::accumulate(w.begin(), w.end(), 0.0);
          mrf::Labelling truth(n);
          double acc_w = 0;
          std::size_t start = 0;
          for (int l = 0; l < C; ++l) {
            acc_w += w[static_cast<std::size_t>(l)];
            const std::size_t end = l == C - 1 ? n : static_cast<std::size_t>(std::llround(acc_w / wsum * n));
            for (std::size_t i = start; i < end; ++i) truth[order[i]] = static_cast<mrf::Label>(l);
            start = end;
          }
          Normal normal(1000 + seed);
          Eigen::MatrixXd y(static_cast<Eigen::Index>(n), 1);
          for (std::size_t s = 0; s < n; ++s) y(static_cast<Eigen::Index>(s), 0) = truth[s] * snr + normal();

          mrf::LabelOptions o;
          o.labels = C;
          o.seed = seed;
          o.optimizer.schedule.threads = 1;
          const Timed plain = timed_label(graph, y, o, repeat);
          o.certify = true;
          int certify_iterations = 0;  // of the last certified run (every run does the same)
          o.optimizer.trws.on_sweep = [&certify_iterations](const mrf::SweepInfo& info) {
            certify_iterations = info.sweep;
            return true;
          };
          const Timed cert = timed_label(graph, y, o, repeat);
          o.optimizer.trws.on_sweep = nullptr;
          iterations.push_back(certify_iterations);
          mrf::LabelOptions t = o;
          t.certify = false;
          t.optimizer.method = mrf::Optimizer::trws;
          const Timed trws_run = timed_label(graph, y, t, repeat);

          const mrf::LabelResult& r = cert.result;
          const double U = r.final_energy, L = *r.lower_bound;
          ++cases;
          gaps.push_back(*r.gap);
          per_site.push_back(*r.gap_per_site);
          met += *r.gap <= 0.005 || *r.gap_per_site <= 1e-3;
          same_labels += r.labels == plain.result.labels;
          certifier_below += r.certify_energy && *r.certify_energy < U;
          ratios.push_back(cert.seconds / plain.seconds);
          default_s.push_back(plain.seconds);
          certify_s.push_back(r.seconds.certify);
          const double excess = (trws_run.result.final_energy - plain.result.final_energy) / std::abs(plain.result.final_energy);
          trws_excess.push_back(excess);
          trws_ratios.push_back(trws_run.seconds / plain.seconds);
          if (print_cases)
            std::printf("%-14s %2d %-5s %4.1f %14.6f %14.6f %8.4f%% %9.2e %4d %7.3fs %7.3fs %5.2fx %+9.4f%% %5.2fx\n", name,
                        C, unbalanced ? "4:1" : "equal", snr, U, L, 100 * *r.gap, *r.gap_per_site, certify_iterations, plain.seconds,
                        cert.seconds, cert.seconds / plain.seconds, 100 * excess, trws_run.seconds / plain.seconds);
        }
  }
  std::printf("\n%zu cases (C = 3-5, dmu/sigma 1.0-1.5, elephant, dino, lion-head), one thread, best of %d\n", cases,
              repeat);
  std::printf("gap (U - L)/|U|:      median %.4f%%  max %.4f%%\n", 100 * median(gaps), 100 * max_of(gaps));
  std::printf("gap per site:         median %.2e  max %.2e\n", median(per_site), max_of(per_site));
  std::size_t relative = 0, fast = 0;
  for (double g : gaps) relative += g <= 0.005;
  for (double r : ratios) fast += r <= 3.0;
  std::printf("goal (gap <= 0.5%% or <= 1e-3 per site): %zu of %zu (gap <= 0.5%%: %zu)\n", met, cases, relative);
  std::printf("certified / default time: median %.2fx  max %.2fx, within 3x: %zu of %zu (certify stage median %.3f s, "
              "default run median %.3f s)\n",
              median(ratios), max_of(ratios), fast, cases, median(certify_s), median(default_s));
  std::printf("certify's TRW-S iterations: median %.0f  max %.0f  total %.0f\n", median(iterations),
              max_of(iterations), std::accumulate(iterations.begin(), iterations.end(), 0.0));
  std::printf("labels with certify = without: %zu of %zu; TRW-S labelling below the result: %zu\n", same_labels, cases,
              certifier_below);
  std::vector<double> sorted = trws_excess;
  std::sort(sorted.begin(), sorted.end());
  std::printf("--optimizer trws: final U vs default (U_trws - U_def)/|U_def| median %+.4f%%  min %+.4f%%  max %+.4f%%; "
              "time vs default median %.2fx\n",
              100 * median(trws_excess), 100 * sorted.front(), 100 * sorted.back(), median(trws_ratios));
  return 0;
}
