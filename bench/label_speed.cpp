// SPDX-License-Identifier: GPL-3.0-or-later
// Speed of `label` on one mesh, stage by stage, in-process and on one core:
// the annealing's site updates per second, and read-to-write seconds.
//
//   bench_label_speed [MESH] [C] [REPEATS]     (default: bunny00.off, 3, 5)
//
// Prints the best of REPEATS runs for each figure, and the ratio to the
// paper's throughput (Table 1: Blade, 40K vertices, 50 sweeps in 28.9 s).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include <mrf/anneal.hpp>
#include <mrf/energy.hpp>
#include <mrf/label.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/vertex_attribute.hpp>
#include <mrf/mesh/vertex_sites.hpp>
#include <mrf/mesh/write_labelled_mesh.hpp>
#include <mrf/text_io.hpp>

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

int main(int argc, char** argv) {
  const std::string mesh_path = argc > 1 ? argv[1] : std::string(MESHMRF_DATA_DIR) + "/bunny00.off";
  const int C = argc > 2 ? std::stoi(argv[2]) : 3;
  const int repeats = argc > 3 ? std::stoi(argv[3]) : 5;
  const std::string out_dir = std::filesystem::temp_directory_path().string();
  double best_total = 1e300, best_anneal = 1e300, best_read = 1e300, best_attr = 1e300, best_write = 1e300;
  double best_rest = 1e300;
  std::size_t n = 0;
  int sweeps = 0;
  for (int rep = 0; rep < repeats; ++rep) {
    const double t0 = now();
    const mrf::mesh::MeshInput in = mrf::mesh::read_mesh(mesh_path);
    const mrf::SiteGraph graph = mrf::mesh::vertex_site_graph(in.mesh);
    const double t1 = now();
    const Eigen::MatrixXd y = mrf::mesh::vertex_attribute(in, "mean-curvature");
    const double t2 = now();
    mrf::LabelOptions o = mrf::LabelOptions::paper();  // the paper's pipeline, Gaussian NLL, one thread
    o.observation = mrf::ObservationEnergy::nll;
    o.optimizer.schedule.threads = 1;
    o.labels = C;
    o.seed = 1;
    const mrf::LabelResult r = mrf::label(graph, y, o);
    const double t3 = now();
    mrf::mesh::write_labelled_ply(out_dir + "/meshmrf-bench.ply", in.mesh, r.labels, true);
    mrf::write_labels_file(out_dir + "/meshmrf-bench.txt", r.labels);
    const double t4 = now();
    n = graph.size();
    sweeps = static_cast<int>(r.trace.size());
    best_total = std::min(best_total, t4 - t0);
    best_read = std::min(best_read, t1 - t0);
    best_attr = std::min(best_attr, t2 - t1);
    best_anneal = std::min(best_anneal, r.seconds.anneal);
    best_rest = std::min(best_rest, r.seconds.kmeans + r.seconds.filter + r.seconds.estimate);
    best_write = std::min(best_write, t4 - t3);
  }
  std::filesystem::remove(out_dir + "/meshmrf-bench.ply");
  std::filesystem::remove(out_dir + "/meshmrf-bench.txt");
  const double updates = static_cast<double>(n) * sweeps / best_anneal;
  const double paper = 40000.0 * 50 / 28.9;
  std::printf("mesh %s: %zu sites, C = %d, %d sweeps, best of %d\n", mesh_path.c_str(), n, C, sweeps, repeats);
  std::printf("read+graph %.4f s, attribute %.4f s, kmeans+filter+estimate %.4f s, anneal %.4f s, write %.4f s\n",
              best_read, best_attr, best_rest, best_anneal, best_write);
  std::printf("anneal: %.1f million site updates/s (paper: %.3f million/s, ratio %.0fx)\n", updates / 1e6,
              paper / 1e6, updates / paper);
  std::printf("whole label pipeline, read to write: %.4f s\n", best_total);

  // Annealing alone on 1 and 2 threads (identical labels by construction).
  const mrf::mesh::MeshInput in = mrf::mesh::read_mesh(mesh_path);
  const mrf::SiteGraph graph = mrf::mesh::vertex_site_graph(in.mesh);
  const Eigen::MatrixXd y = mrf::mesh::vertex_attribute(in, "mean-curvature");
  mrf::LabelOptions o = mrf::LabelOptions::paper();
  o.observation = mrf::ObservationEnergy::nll;
  o.optimizer.schedule.threads = 1;
  o.labels = C;
  const mrf::LabelResult r = mrf::label(graph, y, o);
  const mrf::Energy energy(graph, r.model, y);
  double best[2] = {1e300, 1e300};
  for (int rep = 0; rep < repeats; ++rep)
    for (int t = 1; t <= 2; ++t) {
      mrf::AnnealOptions a;
      a.threads = t;
      const double s0 = now();
      mrf::anneal(energy, r.filtered_labels, a);
      best[t - 1] = std::min(best[t - 1], now() - s0);
    }
  std::printf("anneal 1 thread %.4f s (%.1f M updates/s), 2 threads %.4f s (%.1f M updates/s): speed-up %.2fx\n",
              best[0], static_cast<double>(n) * 50 / best[0] / 1e6, best[1],
              static_cast<double>(n) * 50 / best[1] / 1e6, best[0] / best[1]);
  return 0;
}
