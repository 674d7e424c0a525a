// SPDX-License-Identifier: GPL-3.0-or-later
// Million-vertex scale: a Loop-subdivided sample mesh, the whole label
// pipeline without the attribute (site graph, k-means, filter, estimation,
// 50 annealing sweeps) on 1 and 2 threads, and the memory it adds.
//
// Beside each pair of runs, the machine's own two-thread speed-up at that
// moment: a fixed compute loop (no memory traffic) on one thread, then the
// same loop on each of two threads. On a shared virtual machine the second
// core is sometimes slowed by other guests; the probe shows when a low
// pipeline speed-up is the machine's, not the code's.
//
//   bench_scale [MESH] [LEVELS] [C] [REPEATS]  (default: dino.off, 4 levels = 1.0M vertices, 3, best of 3)

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <mrf/label.hpp>
#include <mrf/mesh/generate.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/vertex_sites.hpp>
#include <mrf/random.hpp>

namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // KiB on Linux
}

// A dependent chain of multiplies and adds (about 40 ms on one core): compute
// only, so its two-thread speed-up is the machine's ceiling for any code.
double spin() {
  std::uint64_t x = 1;
  for (std::uint64_t i = 0; i < 40'000'000; ++i) x = x * 6364136223846793005ULL + i;
  return static_cast<double>(x & 1);
}
double sink = 0;  // keeps the loops from being optimised away

// Seconds for spin() on one thread divided by seconds for spin() on each of
// two threads at once.
double machine_speedup() {
  const double t0 = now();
  sink += spin();
  const double t1 = now();
  double out[2] = {0, 0};
  {
    std::jthread other([&] { out[1] = spin(); });
    out[0] = spin();
  }
  const double t2 = now();
  sink += out[0] + out[1];
  return 2.0 * (t1 - t0) / (t2 - t1);
}
}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(MESHMRF_DATA_DIR) + "/dino.off";
  const int levels = argc > 2 ? std::stoi(argv[2]) : 4;
  const int C = argc > 3 ? std::stoi(argv[3]) : 3;
  const mrf::mesh::MeshInput in = mrf::mesh::read_mesh(path);
  const mrf::mesh::SurfaceMesh mesh = mrf::mesh::loop_subdivide(in.mesh, levels);
  const std::size_t n = mesh.number_of_vertices();
  // Attribute stand-in: height plus noise (the attribute is not timed here).
  Eigen::MatrixXd y(static_cast<Eigen::Index>(n), 1);
  mrf::SplitMix64 rng(1);
  for (auto v : mesh.vertices()) y(v.idx(), 0) = mesh.point(v).z() + 0.05 * (rng.uniform() - 0.5);
  const double rss_mesh = peak_rss_mb();
  std::printf("%s, %d Loop levels: %zu vertices, %zu faces; peak RSS with the mesh %.1f MB\n", path.c_str(), levels,
              n, static_cast<std::size_t>(mesh.number_of_faces()), rss_mesh);

  // Best of `repeats` per thread count: one run is about a second, and other
  // processes on the machine can take a core away from it. The thread counts
  // alternate, so that both see the allocator in the same state (the first
  // runs of a process take page faults that later runs, reusing freed memory,
  // do not).
  const int repeats = argc > 4 ? std::stoi(argv[4]) : 3;
  double seconds[2] = {INFINITY, INFINITY};
  double peak_after[2] = {0, 0};
  double first[2] = {0, 0};  // the first run of each count: fresh pages, as in a process of its own
  mrf::Labelling labels[2];
  std::vector<double> ceiling;
  for (int rep = 0; rep < repeats; ++rep) {
    ceiling.push_back(machine_speedup());
    for (int threads = 1; threads <= 2; ++threads) {
      const double t0 = now();
      const mrf::SiteGraph graph = mrf::mesh::vertex_site_graph(mesh, threads);
      const double t1 = now();
      mrf::LabelOptions o = mrf::LabelOptions::paper();  // the paper's pipeline, Gaussian NLL
      o.observation = mrf::ObservationEnergy::nll;
      o.labels = C;
      o.seed = 1;
      o.optimizer.schedule.threads = threads;
      const mrf::LabelResult r = mrf::label(graph, y, o);
      const double t2 = now();
      if (rep == 0) peak_after[threads - 1] = peak_rss_mb(), first[threads - 1] = t2 - t0;
      if (t2 - t0 >= seconds[threads - 1]) continue;
      seconds[threads - 1] = t2 - t0;
      labels[threads - 1] = r.labels;
      std::printf("%d thread(s): site graph %.3f s, kmeans %.3f, filter %.3f, estimate %.3f, anneal %.3f -> total "
                  "%.3f s (%.1f M site updates/s)\n",
                  threads, t1 - t0, r.seconds.kmeans, r.seconds.filter, r.seconds.estimate, r.seconds.anneal, t2 - t0,
                  static_cast<double>(n) * 50 / r.seconds.anneal / 1e6);
    }
  }
  // Peak RSS only grows: the first 1-thread run shows the 1-thread peak.
  for (int threads = 1; threads <= 2; ++threads)
    std::printf("after the first %d-thread run: peak RSS %.1f MB: %.0f bytes per vertex beyond the mesh\n", threads,
                peak_after[threads - 1], (peak_after[threads - 1] - rss_mesh) * 1024 * 1024 / static_cast<double>(n));
  std::printf("first runs (fresh pages): 1 thread %.3f s, 2 threads %.3f s: %.2fx\n", first[0], first[1],
              first[0] / first[1]);
  std::printf("best of %d: 1 thread %.3f s, 2 threads %.3f s\n", repeats, seconds[0], seconds[1]);
  std::printf("2-thread speed-up %.2fx, labels identical: %s\n", seconds[0] / seconds[1],
              labels[0] == labels[1] ? "yes" : "NO");
  std::sort(ceiling.begin(), ceiling.end());
  std::printf("machine's own 2-thread speed-up (compute loop, once per repeat): best %.2fx, median %.2fx, worst %.2fx%s\n",
              ceiling.back(), ceiling[ceiling.size() / 2], ceiling.front(), sink > 1e300 ? "" : "");
  return labels[0] == labels[1] ? 0 : 1;
}
