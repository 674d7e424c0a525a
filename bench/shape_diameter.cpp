// SPDX-License-Identifier: GPL-3.0-or-later
// mrf::mesh::shape_diameter (Embree's rays) against CGAL::sdf_values on the
// same meshes in the same run: seconds of each (ours on 1 and 2 threads, best
// of 3; CGAL's once, it is sequential), and the agreement of the two fields
// (Pearson and Spearman correlation over the faces, both postprocessed).
//
//   bench_shape_diameter MESH|FOLDER... [--cache DIR]
//
// A FOLDER stands for its *.off files (and those of FOLDER/off). --cache DIR
// reads CGAL's values of mesh NAME from DIR/NAME.sdf when it exists (one value
// per face, as bench_psb --cache writes them) and writes them there
// otherwise; a cached mesh shows "cache" for CGAL's seconds.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include <boost/property_map/property_map.hpp>

#include <CGAL/mesh_segmentation.h>

#include <mrf/error.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/shape_diameter.hpp>
#include <mrf/text_io.hpp>

namespace fs = std::filesystem;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n, mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

// Ranks with ties given their mean rank.
std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return v[i] < v[j]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = (static_cast<double>(i + j)) / 2;
    i = j + 1;
  }
  return r;
}

std::vector<fs::path> expand(const std::vector<std::string>& args) {
  std::vector<fs::path> meshes;
  for (const std::string& a : args) {
    if (!fs::is_directory(a)) {
      meshes.emplace_back(a);
      continue;
    }
    const fs::path dir = fs::is_directory(fs::path(a) / "off") ? fs::path(a) / "off" : fs::path(a);
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".off") found.push_back(e.path());
    std::sort(found.begin(), found.end(), [](const fs::path& x, const fs::path& y) {
      const std::string a = x.stem().string(), b = y.stem().string();
      return a.size() != b.size() ? a.size() < b.size() : a < b;
    });
    meshes.insert(meshes.end(), found.begin(), found.end());
  }
  return meshes;
}

}  // namespace

int main(int argc, char** argv) try {
  std::vector<std::string> inputs;
  std::string cache;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--cache" && i + 1 < argc) cache = argv[++i];
    else inputs.push_back(arg);
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "usage: bench_shape_diameter MESH|FOLDER... [--cache DIR]\n");
    return 2;
  }
  if (!cache.empty()) fs::create_directories(cache);
  std::printf("%-14s %8s | %9s %8s %8s | %7s %7s | %8s %8s | %s\n", "mesh", "faces", "CGAL s", "ours 1t", "ours 2t",
              "x 1t", "x 2t", "Pearson", "Spearman", "2t = 1t, no value, degenerate");
  double min_pearson = 1, min_spearman = 1;
  for (const fs::path& path : expand(inputs)) {
    const mrf::mesh::MeshInput input = mrf::mesh::read_mesh(path.string());
    const auto& mesh = input.mesh;
    const std::size_t faces = mesh.number_of_faces();

    std::vector<double> cgal(faces);
    double cgal_seconds = 0;
    const fs::path cached = cache.empty() ? fs::path() : fs::path(cache) / (path.stem().string() + ".sdf");
    if (!cache.empty() && fs::exists(cached)) {
      const Eigen::MatrixXd m = mrf::read_matrix_file(cached.string(), faces, "face");
      for (std::size_t f = 0; f < faces; ++f) cgal[f] = m(static_cast<Eigen::Index>(f), 0);
    } else {
      const double t = now();
      CGAL::sdf_values(mesh, boost::make_iterator_property_map(cgal.begin(), get(boost::face_index, mesh)));
      cgal_seconds = now() - t;
      if (!cache.empty())
        mrf::write_file_atomically(cached.string(), [&](std::ostream& os) {
          char line[32];
          for (const double v : cgal) os << (std::snprintf(line, sizeof line, "%.17g\n", v), line);
        }, false);
    }

    mrf::mesh::ShapeDiameterResult ours[2];
    double seconds[2] = {INFINITY, INFINITY};
    for (int run = 0; run < 3; ++run)
      for (unsigned t = 1; t <= 2; ++t) {
        mrf::mesh::ShapeDiameterOptions o;
        o.threads = t;
        const double start = now();
        ours[t - 1] = mrf::mesh::shape_diameter(mesh, o);
        seconds[t - 1] = std::min(seconds[t - 1], now() - start);
      }
    const double p = pearson(ours[0].values, cgal), s = pearson(ranks(ours[0].values), ranks(cgal));
    min_pearson = std::min(min_pearson, p);
    min_spearman = std::min(min_spearman, s);
    const std::string cgal_time = cgal_seconds > 0 ? std::to_string(cgal_seconds).substr(0, 6) : "cache";
    char x1[16] = "-", x2[16] = "-";
    if (cgal_seconds > 0) {
      std::snprintf(x1, sizeof x1, "%.0f", cgal_seconds / seconds[0]);
      std::snprintf(x2, sizeof x2, "%.0f", cgal_seconds / seconds[1]);
    }
    std::printf("%-14s %8zu | %9s %8.4f %8.4f | %7s %7s | %8.4f %8.4f | %s, %zu, %zu\n",
                path.stem().string().c_str(), faces, cgal_time.c_str(), seconds[0], seconds[1], x1, x2, p, s,
                ours[0].values == ours[1].values ? "yes" : "NO", ours[0].faces_without_value,
                ours[0].degenerate_faces);
    std::fflush(stdout);
  }
  std::printf("lowest Pearson %.4f, lowest Spearman %.4f\n", min_pearson, min_spearman);
  return 0;
} catch (const mrf::Error& e) {
  std::fprintf(stderr, "bench_shape_diameter: %s\n", e.what());
  return 1;
}
