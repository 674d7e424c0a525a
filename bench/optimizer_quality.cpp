// SPDX-License-Identifier: GPL-3.0-or-later
// Planted-partition energy quality of every optimizer.
//
//   bench_optimizer_quality [SEEDS] [MESH...]     (default: 10 seeds, elephant.off bunny00.off)
//
// On a real mesh (vertex sites), C = 2. The planted truth is the split of the
// vertices at the median x coordinate: truth_s = 1 when x_s is above the
// median, else 0 (spatially coherent; its region count, i.e. the connected
// components of each side, is printed as "true regions"). The attribute is
// y_s = truth_s · Δμ + N(0, σ²) with Δμ = σ = 1 (Δμ/σ = 1), drawn by
// Box–Muller from SplitMix64 seeded with the seed number.
//
// For each seed, mrf::label runs with that seed, the default model options
// (nll observation energy, one median-filter pass), one thread, certify = true
// (the exact minimum U* of the model it used, by one minimum cut), and each
// optimizer configuration. Per configuration, over the seeds:
//   gap      (U_final − U*) / |U*|, median and max
//   acc      fraction of vertices whose label equals the truth (best of the
//            two label matchings), median
//   regions  connected regions of equal label (mrf::find_regions), median
//   opt_s    seconds of the optimizer stage (all ICE rounds), median
//   total_s  seconds of label() without the certificate, median
// The table is printed for Estimation::paper and for Estimation::ice.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <mrf/label.hpp>
#include <mrf/random.hpp>
#include <mrf/regions.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/vertex_sites.hpp>

#include "bench_support.hpp"

namespace {

using meshmrf_bench::median;
using meshmrf_bench::Normal;

struct Config {
  const char* name;
  mrf::Optimizer method;
  bool polish;
};

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::stoi(argv[1]) : 10;
  std::vector<std::string> meshes;
  for (int i = 2; i < argc; ++i) meshes.push_back(argv[i]);
  if (meshes.empty())
    meshes = {std::string(MESHMRF_DATA_DIR) + "/elephant.off", std::string(MESHMRF_DATA_DIR) + "/bunny00.off"};
  const double delta_mu = 1.0, sigma = 1.0;
  const std::vector<Config> configs = {
      {"anneal (paper)", mrf::Optimizer::anneal, false}, {"anneal + polish", mrf::Optimizer::anneal, true},
      {"gibbs", mrf::Optimizer::gibbs, false},           {"gibbs + polish", mrf::Optimizer::gibbs, true},
      {"icm", mrf::Optimizer::icm, false},               {"expansion", mrf::Optimizer::expansion, false},
      {"exact", mrf::Optimizer::exact, false},
  };
  std::printf("planted partition, C = 2, truth = x above the median, y = truth*dmu + N(0, sigma), dmu/sigma = %.2f, "
              "%d seeds, 1 thread\n",
              delta_mu / sigma, seeds);

  for (const std::string& path : meshes) {
    const mrf::mesh::MeshInput in = mrf::mesh::read_mesh(path);
    const mrf::SiteGraph graph = mrf::mesh::vertex_site_graph(in.mesh);
    const std::size_t n = graph.size();
    std::vector<double> xs;
    for (auto v : in.mesh.vertices()) xs.push_back(in.mesh.point(v).x());
    std::vector<double> sorted = xs;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 2), sorted.end());
    const double x_median = sorted[n / 2];
    mrf::Labelling truth(n);
    for (std::size_t s = 0; s < n; ++s) truth[s] = xs[s] > x_median ? 1 : 0;
    const std::size_t true_regions = mrf::find_regions(graph, truth).count();

    for (const mrf::Estimation estimation : {mrf::Estimation::paper, mrf::Estimation::ice}) {
      const char* est_name = estimation == mrf::Estimation::paper ? "paper" : "ice";
      std::printf("\n%s: %zu vertices, true regions %zu, estimation %s\n", path.c_str(), n, true_regions, est_name);
      std::printf("%-16s %10s %10s %8s %8s %9s %9s %8s\n", "optimizer", "gap_med", "gap_max", "acc_med", "regions",
                  "opt_s", "total_s", "beta_med");
      for (const Config& c : configs) {
        std::vector<double> gaps, accs, regions, opt_s, total_s, betas;
        for (int seed = 0; seed < seeds; ++seed) {
          Normal normal(static_cast<std::uint64_t>(seed) + 1);
          Eigen::MatrixXd y(static_cast<Eigen::Index>(n), 1);
          for (std::size_t s = 0; s < n; ++s) y(static_cast<Eigen::Index>(s), 0) = truth[s] * delta_mu + sigma * normal();
          mrf::LabelOptions o;
          o.labels = 2;
          o.seed = static_cast<std::uint64_t>(seed);
          o.estimation.strategy = estimation;
          o.optimizer.method = c.method;
          o.optimizer.polish = c.polish;
          o.optimizer.schedule.threads = 1;
          o.certify = true;
          const mrf::LabelResult r = mrf::label(graph, y, o);
          gaps.push_back((r.final_energy - *r.optimum) / std::abs(*r.optimum));  // relative to U*, as §2 states
          std::size_t agree = 0;
          for (std::size_t s = 0; s < n; ++s) agree += r.labels[s] == truth[s];
          const double acc = static_cast<double>(agree) / static_cast<double>(n);
          accs.push_back(std::max(acc, 1.0 - acc));
          regions.push_back(static_cast<double>(mrf::find_regions(graph, r.labels).count()));
          opt_s.push_back(r.seconds.anneal);
          total_s.push_back(r.seconds.kmeans + r.seconds.filter + r.seconds.estimate + r.seconds.anneal);
          betas.push_back(r.model.beta);
        }
        std::printf("%-16s %9.4f%% %9.4f%% %8.4f %8.0f %9.4f %9.4f %8.3f\n", c.name, 100 * median(gaps),
                    100 * *std::max_element(gaps.begin(), gaps.end()), median(accs), median(regions), median(opt_s),
                    median(total_s), median(betas));
      }
    }
  }
  return 0;
}
