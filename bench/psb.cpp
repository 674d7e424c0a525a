// SPDX-License-Identifier: GPL-3.0-or-later
// mrf::mesh::segment against human segmentations (the Princeton Segmentation
// Benchmark's layout) and against CGAL's SDF segmentation on the same values:
//
//   bench_psb PSB_DIR [--sdf ours|cgal] [--cache DIR] [--only ID,ID,...] [--labels C] [--parts N]
//             [--min-part F] [--price L] [--concave A] [--smooth K] [--weights W] [--log A] [--seed S] [--cgal-clusters K] [--no-cgal] [--write DIR]
//
// PSB_DIR holds off/ID.off and seg/ID/*.seg (one segment id per face, file
// order). For every mesh: the shape diameter function once, by
// mrf::mesh::shape_diameter (--sdf ours, the default, what `segment` uses) or
// by CGAL::sdf_values (--sdf cgal; read from --cache DIR when there, written
// there the first time: ID.sdf, one value per face), then
// mrf::mesh::segment on those values with its defaults (or the options given),
// CGAL::segmentation_from_sdf_values with K = 5 clusters, and one segment.
// Each is scored by the Rand-index error against every human segmentation of
// the mesh (1 − the fraction of unordered face pairs on which the two agree),
// averaged over the humans; the set's score is the mean over meshes. Segment
// counts are compared with the median count of the humans; "human" is the
// mean error of the humans against each other (over their pairs), the
// agreement a segmentation can hope for. --write DIR writes segment's parts as
// DIR/ID.seg. Single thread, wall-clock seconds; not a test.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include <CGAL/mesh_segmentation.h>

#include <mrf/enum_names.hpp>
#include <mrf/error.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/segment.hpp>
#include <mrf/mesh/shape_diameter.hpp>
#include <mrf/text_io.hpp>

#include "bench_support.hpp"

namespace fs = std::filesystem;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Rand-index error of two segmentations of the same n faces, from their
// contingency table: with S_a = Σ_i C(a_i, 2) over the segments of a (pairs
// together in a), S_b likewise and S_ab = Σ_ij C(n_ij, 2) (together in both),
// the pairs on which they disagree are S_a + S_b − 2 S_ab.
double rand_index_error(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  if (a.size() != b.size()) throw mrf::Error("segmentations of different face counts");
  const auto pairs = [](double k) { return k * (k - 1) / 2; };
  std::unordered_map<std::uint32_t, double> ca, cb;
  std::unordered_map<std::uint64_t, double> cab;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ++ca[a[i]];
    ++cb[b[i]];
    ++cab[(std::uint64_t(a[i]) << 32) | b[i]];
  }
  double sa = 0, sb = 0, sab = 0;
  for (const auto& [k, v] : ca) sa += pairs(v);
  for (const auto& [k, v] : cb) sb += pairs(v);
  for (const auto& [k, v] : cab) sab += pairs(v);
  const double all = pairs(static_cast<double>(a.size()));
  return all > 0 ? (sa + sb - 2 * sab) / all : 0.0;
}

std::vector<std::uint32_t> read_seg(const fs::path& path, std::size_t faces) {
  std::ifstream in(path);
  if (!in) throw mrf::Error(path.string() + ": cannot read");
  std::vector<std::uint32_t> seg;
  long long v = 0;
  while (in >> v) {
    if (v < 0) throw mrf::Error(path.string() + ": negative segment id");
    seg.push_back(static_cast<std::uint32_t>(v));
  }
  if (seg.size() != faces)
    throw mrf::Error(path.string() + ": " + std::to_string(seg.size()) + " ids for " + std::to_string(faces) +
                     " faces");
  return seg;
}

std::size_t count_segments(const std::vector<std::uint32_t>& s) {
  std::vector<std::uint32_t> sorted = s;
  std::sort(sorted.begin(), sorted.end());
  return static_cast<std::size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
}

struct Row {
  std::string id;
  std::size_t faces = 0, humans = 0;
  double human_count = 0;  // median over the humans
  double ours = 0, cgal = 0, one = 0, human = 0;  // human: each human against the others
  std::size_t ours_count = 0, cgal_count = 0, regions = 0;
  double ours_seconds = 0, cgal_seconds = 0, sdf_seconds = 0;
};

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string part; std::getline(ss, part, ',');)
    if (!part.empty()) out.push_back(part);
  return out;
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_psb PSB_DIR [--sdf ours|cgal] [--cache DIR] [--only ID,...] [--labels C] [--parts N] "
                         "[--min-part F] [--price L] [--concave A] [--smooth K] [--weights W] [--log A] [--seed S] [--cgal-clusters K] [--no-cgal] [--write DIR]\n");
    return 2;
  }
  const fs::path dir = argv[1];
  std::string cache, write_dir;
  bool cgal_sdf = false;
  std::vector<std::string> only;
  mrf::mesh::SegmentOptions options;
  options.label.optimizer.schedule.threads = 1;
  int cgal_clusters = 5;
  bool cgal = true;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw mrf::Error(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--cache") cache = value();
    else if (arg == "--sdf") {
      const std::string v = value();
      if (v != "ours" && v != "cgal") throw mrf::Error("--sdf takes ours or cgal");
      cgal_sdf = v == "cgal";
    }
    else if (arg == "--only") only = split(value());
    else if (arg == "--labels") options.labels = std::stoi(value());
    else if (arg == "--parts") options.parts = std::stoul(value());
    else if (arg == "--min-part") options.min_part = std::stod(value());
    else if (arg == "--price") options.boundary_price = std::stod(value());
    else if (arg == "--concave") options.concave_angle = std::stod(value());
    else if (arg == "--smooth") options.smooth_boundary = std::stod(value());
    else if (arg == "--weights")
      options.weights.scheme = mrf::parse_enum(mrf::mesh::weight_scheme_names, value(), "--weights");
    else if (arg == "--log") options.log_normalisation = std::stod(value());
    else if (arg == "--seed") options.label.seed = std::stoull(value());
    else if (arg == "--cgal-clusters") cgal_clusters = std::stoi(value());
    else if (arg == "--no-cgal") cgal = false;
    else if (arg == "--write") write_dir = value();
    else throw mrf::Error("unknown option " + arg);
  }
  if (!cache.empty()) fs::create_directories(cache);

  std::vector<std::string> ids;
  for (const fs::directory_entry& e : fs::directory_iterator(dir / "off"))
    if (e.path().extension() == ".off") ids.push_back(e.path().stem().string());
  std::sort(ids.begin(), ids.end(), [](const std::string& a, const std::string& b) {
    return a.size() != b.size() ? a.size() < b.size() : a < b;
  });
  if (!only.empty())
    ids.erase(std::remove_if(ids.begin(), ids.end(),
                             [&](const std::string& id) { return std::find(only.begin(), only.end(), id) == only.end(); }),
              ids.end());
  if (ids.empty()) throw mrf::Error(dir.string() + ": no off/*.off meshes");

  std::printf("segment: C %d, parts %s, min part %g, price %g, concave %g, smooth %g, log %g; CGAL %d clusters\n",
              options.labels, options.parts ? std::to_string(options.parts).c_str() : "auto", options.min_part,
              options.boundary_price, options.concave_angle, options.smooth_boundary, options.log_normalisation, cgal_clusters);
  std::printf("%-5s %6s %3s | %6s %6s | %7s %5s %5s | %7s %5s | %7s | %6s %6s %6s\n", "mesh", "faces", "hum", "human",
              "human#",
              "segment", "#", "reg", "CGAL", "#", "one", "s seg", "s CGAL", "s SDF");
  std::vector<Row> rows;
  for (const std::string& id : ids) {
    Row row;
    row.id = id;
    const mrf::mesh::MeshInput input = mrf::mesh::read_mesh((dir / "off" / (id + ".off")).string());
    const auto& mesh = input.mesh;
    row.faces = mesh.number_of_faces();

    std::vector<std::vector<std::uint32_t>> humans;
    std::vector<fs::path> seg_files;
    for (const fs::directory_entry& e : fs::directory_iterator(dir / "seg" / id))
      if (e.path().extension() == ".seg") seg_files.push_back(e.path());
    std::sort(seg_files.begin(), seg_files.end());
    std::vector<double> human_counts;
    for (const fs::path& p : seg_files) {
      humans.push_back(read_seg(p, row.faces));
      human_counts.push_back(static_cast<double>(count_segments(humans.back())));
    }
    row.humans = humans.size();
    row.human_count = meshmrf_bench::median(human_counts);

    // The shape diameter function, computed once per mesh.
    std::vector<double> sdf(row.faces);
    const fs::path cached = cache.empty() ? fs::path() : fs::path(cache) / (id + ".sdf");
    if (!cgal_sdf) {
      mrf::mesh::ShapeDiameterOptions o;
      o.threads = 1;
      const double t = now();
      sdf = mrf::mesh::shape_diameter(mesh, o).values;
      row.sdf_seconds = now() - t;
    } else if (!cache.empty() && fs::exists(cached)) {
      const Eigen::MatrixXd m = mrf::read_matrix_file(cached.string(), row.faces, "face");
      for (std::size_t f = 0; f < row.faces; ++f) sdf[f] = m(static_cast<Eigen::Index>(f), 0);
    } else {
      const double t = now();
      CGAL::sdf_values(mesh, boost::make_iterator_property_map(sdf.begin(), get(boost::face_index, mesh)));
      row.sdf_seconds = now() - t;
      if (!cache.empty())
        mrf::write_file_atomically(cached.string(), [&](std::ostream& os) {
          char line[32];
          for (const double v : sdf) os << (std::snprintf(line, sizeof line, "%.17g\n", v), line);
        }, false);
    }
    Eigen::MatrixXd y(static_cast<Eigen::Index>(row.faces), 1);
    for (std::size_t f = 0; f < row.faces; ++f) y(static_cast<Eigen::Index>(f), 0) = sdf[f];

    double t = now();
    const mrf::mesh::SegmentResult ours = mrf::mesh::segment(input, y, options);
    row.ours_seconds = now() - t;
    row.ours_count = ours.count();
    if (!write_dir.empty()) {
      std::ofstream out(fs::path(write_dir) / (id + ".seg"));
      for (const std::uint32_t s : ours.segments) out << s << '\n';
    }
    row.regions = ours.regions;

    std::vector<std::uint32_t> theirs(row.faces, 0);
    if (cgal) {
      std::vector<std::size_t> segment(row.faces);
      t = now();
      row.cgal_count = CGAL::segmentation_from_sdf_values(
          mesh, boost::make_iterator_property_map(sdf.begin(), get(boost::face_index, mesh)),
          boost::make_iterator_property_map(segment.begin(), get(boost::face_index, mesh)), cgal_clusters);
      row.cgal_seconds = now() - t;
      for (std::size_t f = 0; f < row.faces; ++f) theirs[f] = static_cast<std::uint32_t>(segment[f]);
    }
    double human_pairs = 0;
    for (std::size_t i = 0; i < humans.size(); ++i)
      for (std::size_t j = i + 1; j < humans.size(); ++j) {
        row.human += rand_index_error(humans[i], humans[j]);
        ++human_pairs;
      }
    if (human_pairs > 0) row.human /= human_pairs;
    const std::vector<std::uint32_t> one(row.faces, 0);
    for (const auto& h : humans) {
      row.ours += rand_index_error(ours.segments, h) / static_cast<double>(humans.size());
      row.cgal += rand_index_error(theirs, h) / static_cast<double>(humans.size());
      row.one += rand_index_error(one, h) / static_cast<double>(humans.size());
    }
    const std::string sdf_time = row.sdf_seconds > 0 ? std::to_string(row.sdf_seconds).substr(0, 5) : "cache";
    std::printf("%-5s %6zu %3zu | %6.3f %6.1f | %7.3f %5zu %5zu | %7.3f %5zu | %7.3f | %6.2f %6.2f %6s\n", id.c_str(),
                row.faces, row.humans, row.human, row.human_count, row.ours, row.ours_count, row.regions,
                cgal ? row.cgal : NAN, row.cgal_count, row.one, row.ours_seconds, row.cgal_seconds,
                sdf_time.c_str());
    std::fflush(stdout);
    rows.push_back(row);
  }

  double ours = 0, theirs = 0, one = 0, human = 0;
  std::vector<double> ours_counts, cgal_counts, human_counts, ratios;
  std::size_t within = 0;
  for (const Row& r : rows) {
    ours += r.ours / static_cast<double>(rows.size());
    theirs += r.cgal / static_cast<double>(rows.size());
    one += r.one / static_cast<double>(rows.size());
    human += r.human / static_cast<double>(rows.size());
    ours_counts.push_back(static_cast<double>(r.ours_count));
    cgal_counts.push_back(static_cast<double>(r.cgal_count));
    human_counts.push_back(r.human_count);
    const double ratio = static_cast<double>(r.ours_count) / r.human_count;
    ratios.push_back(ratio);
    within += ratio >= 0.5 && ratio <= 2.0;
  }
  const std::string set = "set of " + std::to_string(rows.size()) + " meshes";
  std::printf("\n%-28s %9s %17s\n", set.c_str(), "RI error", "segments (median)");
  std::printf("%-28s %9.3f %17.1f\n", "humans against each other", human, meshmrf_bench::median(human_counts));
  std::printf("%-28s %9.3f %17.1f\n", "mrf::mesh::segment", ours, meshmrf_bench::median(ours_counts));
  if (cgal) std::printf("%-28s %9.3f %17.1f\n", "CGAL SDF segmentation", theirs, meshmrf_bench::median(cgal_counts));
  std::printf("%-28s %9.3f %17d\n", "one segment", one, 1);
  std::printf("segment count / human median: median %.2f, within 0.5-2x on %zu of %zu meshes\n",
              meshmrf_bench::median(ratios), within, rows.size());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_psb: error: %s\n", e.what());
  return 1;
}
