// SPDX-License-Identifier: GPL-3.0-or-later
// meshmrf against CGAL's own SDF segmentation, on the same shape diameter
// function values of the faces of one mesh:
//
//   bench_sdf_segmentation [MESH] [C]     (default: bunny00.off, 3)
//
// 1. CGAL::sdf_values once (cone 2π/3, 25 rays, postprocessed), timed;
// 2. meshmrf: face site graph + mrf::label with the SDF as #F x 1
//    observations, C labels, with the settings of `meshmrf label --preset
//    paper` (the paper's estimation and annealing) and of the CLI's defaults
//    (estimation auto, optimizer auto), each on 1 and 2 threads; regions =
//    mrf::find_regions on the face site graph;
// 3. CGAL::segmentation_from_sdf_values(mesh, sdf, segments, C) (its k-means
//    on log-normalised SDF, then α-expansion graph cut, default λ = 0.26),
//    timed; its return value is the segment count.
// One run, wall-clock seconds, best of 5 per timing; not a test.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CGAL/mesh_segmentation.h>

#include <mrf/label.hpp>
#include <mrf/regions.hpp>
#include <mrf/mesh/element_sites.hpp>
#include <mrf/mesh/read_mesh.hpp>

namespace {
void line(const std::string& what, double seconds, const std::string& note = "") {
  std::printf("%-44s %8.3f s%s\n", what.c_str(), seconds, note.c_str());
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

int main(int argc, char** argv) {
  using namespace mrf::mesh;
  const std::string path = argc > 1 ? argv[1] : std::string(MESHMRF_DATA_DIR) + "/bunny00.off";
  const int C = argc > 2 ? std::stoi(argv[2]) : 3;

  double t = now();
  const MeshInput in = read_mesh(path);
  const SurfaceMesh& mesh = in.mesh;
  const double read_seconds = now() - t;
  std::printf("mesh %s: %zu vertices, %zu faces (read in %.3f s)\n", path.c_str(),
              std::size_t(mesh.number_of_vertices()), std::size_t(mesh.number_of_faces()), read_seconds);

  std::vector<double> sdf(mesh.number_of_faces());
  const auto sdf_map = boost::make_iterator_property_map(sdf.begin(), get(boost::face_index, mesh));
  t = now();
  CGAL::sdf_values(mesh, sdf_map);
  const double sdf_seconds = now() - t;
  line("CGAL::sdf_values (shared input):", sdf_seconds);

  // Each timing is the best of `repeats` runs: the labellings take tens of
  // milliseconds, where scheduling noise on a shared machine matters.
  constexpr int repeats = 5;
  auto best_of = [&](auto&& run) {
    double best = INFINITY;
    for (int r = 0; r < repeats; ++r) {
      const double start = now();
      run();
      best = std::min(best, now() - start);
    }
    return best;
  };

  // meshmrf: the face site graph, then mrf::label on the SDF values.
  mrf::SiteGraph graph(0, {}, {});
  const double graph_seconds = best_of([&] { graph = site_graph(mesh, SiteKind::face); });
  Eigen::MatrixXd y(static_cast<Eigen::Index>(sdf.size()), 1);
  for (std::size_t i = 0; i < sdf.size(); ++i) y(static_cast<Eigen::Index>(i), 0) = sdf[i];
  line("meshmrf face site graph (" + std::to_string(graph.pairs().size()) + " pairs):", graph_seconds);

  struct Variant {
    std::string name;
    bool paper;  // --preset paper, else the CLI's defaults
    int threads;
  };
  const std::vector<Variant> variants = {
      {"paper preset, 1 thread", true, 1},
      {"paper preset, 2 threads", true, 2},
      {"CLI default, 1 thread", false, 1},
      {"CLI default, 2 threads", false, 2},
  };
  std::vector<double> totals;
  std::vector<std::size_t> regions;
  std::size_t kmeans_regions = 0;
  std::vector<std::string> warnings;
  for (const Variant& v : variants) {
    mrf::LabelOptions options;
    options.labels = C;
    // As cli/common.cpp sets them.
    options.observation = v.paper ? mrf::ObservationEnergy::paper : mrf::ObservationEnergy::nll;
    options.estimation.strategy = v.paper ? mrf::Estimation::paper : mrf::Estimation::automatic;
    options.optimizer.method = v.paper ? mrf::Optimizer::anneal : mrf::Optimizer::automatic;
    options.optimizer.schedule.threads = v.threads;
    mrf::LabelResult result;
    const double label_seconds = best_of([&] { result = mrf::label(graph, y, options); });
    char note[200];
    std::snprintf(note, sizeof note, "  (k-means %.3f, filter %.3f, estimate %.3f, %s %.3f; beta2 %.3g)",
                  result.seconds.kmeans, result.seconds.filter, result.seconds.estimate,
                  std::string(mrf::to_string(result.optimizer)).c_str(), result.seconds.anneal, result.model.beta2);
    line("meshmrf label, " + v.name + ":", label_seconds, note);
    totals.push_back(graph_seconds + label_seconds);
    regions.push_back(mrf::find_regions(graph, result.labels).count());
    if (v.paper) kmeans_regions = mrf::find_regions(graph, result.kmeans_labels).count();  // the paper's k-means
    warnings = result.warnings;
  }

  // CGAL.
  std::vector<std::size_t> segment(mesh.number_of_faces());
  const auto segment_map = boost::make_iterator_property_map(segment.begin(), get(boost::face_index, mesh));
  std::size_t cgal_segments = 0;
  const double cgal_seconds =
      best_of([&] { cgal_segments = CGAL::segmentation_from_sdf_values(mesh, sdf_map, segment_map, C); });
  line("CGAL::segmentation_from_sdf_values (C = " + std::to_string(C) + "):", cgal_seconds);

  std::printf("\n%-34s %10s %10s %8s\n", "meshmrf (graph + label)", "seconds", "CGAL/ours", "regions");
  for (std::size_t i = 0; i < variants.size(); ++i)
    std::printf("%-34s %10.4f %9.1fx %8zu\n", variants[i].name.c_str(), totals[i], cgal_seconds / totals[i],
                regions[i]);
  std::printf("%-34s %10.4f %9.1fx %8zu\n", "CGAL segmentation_from_sdf_values", cgal_seconds, 1.0, cgal_segments);
  std::printf("(meshmrf's k-means alone: %zu regions)\n", kmeans_regions);
  for (const std::string& w : warnings) std::printf("meshmrf warning: %s\n", w.c_str());
  return 0;
}
