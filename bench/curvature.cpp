// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmark of the normal-cycle curvature's speed:
//   bench_curvature [mesh.off] [repeats]
// default mesh MESHMRF_DATA_DIR/bunny00.off. Prints the best-of-N wall time
// of p = 1 % and p = 5 % on one thread, p = 5 % on two threads, and the ratio.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <thread>

#include <CGAL/IO/OFF.h>

#include "mrf/mesh/normal_cycle_curvature.hpp"
#include "mrf/mesh/surface_mesh.hpp"

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Timing {
  double wall = 1e300;  // best wall-clock time
  double cpu = 1e300;   // process CPU time of that run (all threads)
};

Timing best_time(const mrf::mesh::SurfaceMesh& mesh, double p, unsigned threads, int repeats, double& checksum) {
  Timing best;
  for (int i = 0; i < repeats; ++i) {
    const double c0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    const auto c = mrf::mesh::normal_cycle_curvature(mesh, {.radius = p, .threads = threads});
    const auto t1 = std::chrono::steady_clock::now();
    const double wall = std::chrono::duration<double>(t1 - t0).count();
    if (wall < best.wall) best = {wall, cpu_seconds() - c0};
    checksum = c.mean.sum();
  }
  return best;
}

// Speed-up of two independent busy loops over one: what two threads can get
// from this machine right now (about 2 on an idle two-core machine).
double machine_parallelism() {
  auto spin = [] {
    double x = 0.0;
    for (long i = 0; i < 100000000; ++i) x = x * 0.999999 + 1e-9;
    volatile double sink = x;
    (void)sink;
  };
  auto t0 = std::chrono::steady_clock::now();
  spin();
  spin();
  const double serial = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t0 = std::chrono::steady_clock::now();
  std::thread other(spin);
  spin();
  other.join();
  const double parallel = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return serial / parallel;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(MESHMRF_DATA_DIR) + "/bunny00.off";
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  mrf::mesh::SurfaceMesh mesh;
  if (!CGAL::IO::read_OFF(path, mesh) || mesh.number_of_vertices() == 0) {
    std::fprintf(stderr, "cannot read %s\n", path.c_str());
    return 1;
  }
  std::printf("%s: %zu vertices, %zu faces, best of %d\n", path.c_str(),
              static_cast<std::size_t>(mesh.number_of_vertices()),
              static_cast<std::size_t>(mesh.number_of_faces()), repeats);
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
  const Timing ring = best_time(mesh, 0.0, 1, repeats, s4);
  const Timing t1 = best_time(mesh, 0.01, 1, repeats, s1);
  const Timing t5 = best_time(mesh, 0.05, 1, repeats, s2);
  const Timing t5x2 = best_time(mesh, 0.05, 2, repeats, s3);
  std::printf("normal-cycle 1-ring, 1 thread : %.3f s wall, %.3f s cpu\n", ring.wall, ring.cpu);
  std::printf("normal-cycle p=1%%, 1 thread  : %.3f s wall, %.3f s cpu  (target < 0.3 s)\n", t1.wall, t1.cpu);
  std::printf("normal-cycle p=5%%, 1 thread  : %.3f s wall, %.3f s cpu  (target < 1 s)\n", t5.wall, t5.cpu);
  std::printf("normal-cycle p=5%%, 2 threads : %.3f s wall, %.3f s cpu\n", t5x2.wall, t5x2.cpu);
  std::printf("speed-up 2 threads / 1 thread: %.2fx wall (target >= 1.7x); a loaded machine lowers it\n",
              t5.wall / t5x2.wall);
  std::printf("machine check: two busy loops on two threads ran %.2fx faster than in sequence\n",
              machine_parallelism());
  std::printf("checksums (sum of H): %.12g %.12g %.12g %.12g\n", s4, s1, s2, s3);
  return s2 == s3 ? 0 : 2;  // two threads must reproduce one thread exactly
}
