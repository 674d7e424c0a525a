// SPDX-License-Identifier: GPL-3.0-or-later
// Table 1 of Lavoué & Wolf 2008 re-run: the MRF clustering time of each model
// of the paper's figures, with the attribute of that figure, on one core.
//
//   bench_paper_table [REPEATS]     (default 5)
//
// "MRF seconds" is what the paper times: mrf::label with the paper's pipeline
// (LabelOptions::paper(): k-means → median filter → Derin–Elliott estimation →
// 50 annealing sweeps, T1 = 4, K = 0.97) and the Gaussian negative
// log-likelihood as observation energy (the cost per sweep is the same), one thread, best of REPEATS wall-clock runs. The
// columns pre_s (k-means + filter + estimation) and anneal_s are the best of
// each stage separately, so they need not add up to ours_s. The
// attribute (normal-cycle maximum curvature at the figure's radius, or
// roughness) is timed separately, also on one thread, best of REPEATS.
//
// cpu_s / ratio_cpu: the same with the process's CPU time (best of REPEATS),
// which leaves out the time other processes take on a loaded machine.
//
// Speed ratio per site-sweep = (paper_s / (paper_vertices·50)) /
// (our_s / (our_vertices·50)): how many times less time one site update of the
// whole MRF stage costs here than in the paper. Our sample meshes are smaller
// than the paper's (the paper's Dyno, Lion Head and Blade came from other
// sources), so the per-site ratio is the comparable number, not the seconds.
// Dyno-10 is dino.off Loop-subdivided once; "bunny00" (C = 3, maximum
// curvature at 2%) has no paper row and is compared with the paper's Blade
// rate (40K vertices, 28.9 s). Extra rows: "Blade r=2.5%" uses a radius of
// about 2.5 mean edge lengths, since the figure's 0.5% is only half a mean
// edge on our coarser blade.off (8K vertices; the attribute then warns and
// is nearly the 1-ring estimate); "L1" rows are Lion Head and Blade
// Loop-subdivided once (≈33K vertices), near the paper's sizes.

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <mrf/label.hpp>
#include <mrf/regions.hpp>
#include <mrf/mesh/attribute_spec.hpp>
#include <mrf/mesh/generate.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/vertex_sites.hpp>

namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
/// CPU seconds of this process (one thread runs the MRF): not counting the time
/// the scheduler gives to other processes on a loaded machine.
double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Row {
  const char* model;
  const char* file;
  int loop_levels;    // Loop subdivisions applied to the file
  const char* spec;   // attribute spec (attribute_spec.hpp grammar)
  int C;
  double paper_s;     // Table 1
  double paper_v;     // Table 1 vertex count
  bool paper_row;     // false: compared with the Blade rate
};
}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::stoi(argv[1]) : 5;
  const std::string dir = MESHMRF_DATA_DIR;
  const std::vector<Row> rows = {
      {"Dyno-5", "dino.off", 0, "curvature:max:0.06", 2, 3.2, 5000, true},
      {"Dyno-10", "dino.off", 1, "curvature:max:0.08", 5, 7.1, 10000, true},
      {"Lion Head", "lion-head.off", 0, "roughness::0.05", 2, 25.2, 39000, true},
      {"Blade", "blade.off", 0, "curvature:max:0.005", 3, 28.9, 40000, true},
      {"Blade r=2.5%", "blade.off", 0, "curvature:max:0.025", 3, 28.9, 40000, true},
      {"Lion Head L1", "lion-head.off", 1, "roughness::0.05", 2, 25.2, 39000, true},
      {"Blade L1", "blade.off", 1, "curvature:max:0.005", 3, 28.9, 40000, true},
      {"bunny00", "bunny00.off", 0, "curvature:max:0.02", 3, 28.9, 40000, false},
  };
  std::printf("Lavoue & Wolf 2008, Table 1, re-run: MRF = mrf::label, LabelOptions::paper() with nll (kmeans, "
              "filter, estimate, 50 sweeps anneal), 1 thread, best of %d\n\n",
              repeats);
  std::printf("%-13s %-20s %8s %2s %8s %9s %9s %9s %9s %9s %9s %8s %6s %8s %s\n", "model", "attribute", "vertices",
              "C", "paper_s", "ours_s", "pre_s", "anneal_s", "ratio", "cpu_s", "ratio_cpu", "attr_s", "beta", "regions", "notes");
  double min_ratio = 1e300, min_ratio_cpu = 1e300;
  for (const Row& row : rows) {
    const mrf::mesh::MeshInput in = mrf::mesh::read_mesh(dir + "/" + row.file);
    const mrf::mesh::SurfaceMesh mesh =
        row.loop_levels > 0 ? mrf::mesh::loop_subdivide(in.mesh, row.loop_levels) : in.mesh;
    const mrf::SiteGraph graph = mrf::mesh::vertex_site_graph(mesh);
    const std::size_t n = graph.size();

    mrf::mesh::AttributeSpec spec = mrf::mesh::parse_attribute_spec(row.spec);
    spec.threads = 1;
    mrf::mesh::AttributeReport report;
    Eigen::VectorXd values;
    double best_attr = 1e300;
    for (int r = 0; r < repeats; ++r) {
      const double t0 = now();
      values = mrf::mesh::compute_attribute(mesh, spec, report);
      best_attr = std::min(best_attr, now() - t0);
    }
    const Eigen::MatrixXd y = values;

    mrf::LabelOptions o = mrf::LabelOptions::paper();
    o.observation = mrf::ObservationEnergy::nll;
    o.labels = row.C;
    o.optimizer.schedule.threads = 1;
    double best = 1e300, best_anneal = 1e300, best_pre = 1e300, best_cpu = 1e300;
    mrf::LabelResult result;
    for (int r = 0; r < repeats; ++r) {
      // A graph of its own per run (not timed, as in the paper): the colour
      // classes the annealing visits are computed once per graph, and every
      // timed run is to pay for them.
      const mrf::SiteGraph fresh = mrf::mesh::vertex_site_graph(mesh);
      const double t0 = now(), c0 = cpu_now();
      result = mrf::label(fresh, y, o);
      best = std::min(best, now() - t0);
      best_cpu = std::min(best_cpu, cpu_now() - c0);
      best_anneal = std::min(best_anneal, result.seconds.anneal);
      best_pre = std::min(best_pre, result.seconds.kmeans + result.seconds.filter + result.seconds.estimate);
    }
    const std::size_t regions = mrf::find_regions(graph, result.labels).count();
    const double sweeps = static_cast<double>(result.trace.size());
    const double ratio = (row.paper_s / (row.paper_v * 50.0)) / (best / (static_cast<double>(n) * sweeps));
    const double ratio_cpu = (row.paper_s / (row.paper_v * 50.0)) / (best_cpu / (static_cast<double>(n) * sweeps));
    min_ratio = std::min(min_ratio, ratio);
    min_ratio_cpu = std::min(min_ratio_cpu, ratio_cpu);

    std::string notes;
    if (row.loop_levels > 0) notes += "Loop x" + std::to_string(row.loop_levels) + "; ";
    if (!row.paper_row) notes += "no paper row: vs Blade rate; ";
    if (report.radius > 0) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "r = %.4g = %.1f mean edges; ", report.radius,
                    report.radius / report.mean_edge_length);
      notes += buf;
    }
    if (!report.warnings.empty()) notes += "attr warnings: " + std::to_string(report.warnings.size()) + "; ";
    if (result.prior.fallback) notes += "estimation fallback; ";
    std::printf("%-13s %-20s %8zu %2d %8.1f %9.4f %9.4f %9.4f %8.0fx %9.4f %8.0fx %8.3f %6.3f %8zu %s\n", row.model,
                row.spec, n, row.C, row.paper_s, best, best_pre, best_anneal, ratio, best_cpu, ratio_cpu, best_attr, result.model.beta, regions, notes.c_str());
    for (const std::string& w : report.warnings) std::printf("           attribute warning: %s\n", w.c_str());
  }
  std::printf("\nsmallest per-site-sweep speed ratio: %.0fx wall, %.0fx CPU time (goal >= 1000x)\n", min_ratio,
              min_ratio_cpu);
  return 0;
}
