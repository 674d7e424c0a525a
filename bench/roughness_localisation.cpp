// SPDX-License-Identifier: GPL-3.0-or-later
// Localisation of noise by the default roughness, as `meshmrf label MESH -a roughness -k 2`
// with the default preset, estimation and optimizer:
//
//   bench_roughness_localisation [--check] [--seed S] [--write DIR] [MESH...]
//
// default meshes MESHMRF_DATA_DIR/{lion-head,bunny00,armadillo}.off. For each mesh and
// each amplitude a ∈ {0.3, 1} mean edge lengths, every vertex whose x lies above the
// median x is moved along its unit vertex normal (area-weighted face normals of the
// clean mesh) by a · ē · U(−1, 1), U drawn for every vertex in index order from
// SplitMix64(S) (default S = 2008). The noised mesh is labelled with two labels on
// its roughness; the label with the larger mean roughness is the rough one. Prints
// per mesh and amplitude the share of the noised vertices in the rough label, the
// share of the clean vertices in the smooth label, and the seconds of the roughness
// and of the labelling (all threads). --write DIR also writes each noised mesh as
// DIR/NAME-aA.off, to run the command itself on it. With --check the exit status is
// 1 when any share is below 0.95 (2 on bad arguments or input).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <mrf/error.hpp>
#include <mrf/label.hpp>
#include <mrf/random.hpp>

#include "mrf/mesh/attribute_spec.hpp"
#include "mrf/mesh/mesh_scale.hpp"
#include "mrf/mesh/read_mesh.hpp"
#include "mrf/mesh/vertex_sites.hpp"

namespace {

using mrf::mesh::SurfaceMesh;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Eigen::Vector3d position(const SurfaceMesh& m, SurfaceMesh::Vertex_index v) {
  const auto& p = m.point(v);
  return {p.x(), p.y(), p.z()};
}

// Unit area-weighted vertex normals (zero where the faces around a vertex cancel).
std::vector<Eigen::Vector3d> vertex_normals(const SurfaceMesh& m) {
  std::vector<Eigen::Vector3d> n(m.number_of_vertices(), Eigen::Vector3d::Zero());
  for (auto f : m.faces()) {
    std::vector<SurfaceMesh::Vertex_index> vs;
    for (auto v : m.vertices_around_face(m.halfedge(f))) vs.push_back(v);
    Eigen::Vector3d twice_area = Eigen::Vector3d::Zero();  // polygon: Σ p_k × p_{k+1}
    for (std::size_t k = 0; k < vs.size(); ++k)
      twice_area += position(m, vs[k]).cross(position(m, vs[(k + 1) % vs.size()]));
    for (auto v : vs) n[v.idx()] += twice_area;
  }
  for (Eigen::Vector3d& x : n)
    if (x.norm() > 0.0) x.normalize();
  return n;
}

void write_off(const std::string& path, const SurfaceMesh& m) {
  std::ofstream out(path);
  out.precision(17);
  out << "OFF\n" << m.number_of_vertices() << ' ' << m.number_of_faces() << " 0\n";
  for (auto v : m.vertices()) out << m.point(v).x() << ' ' << m.point(v).y() << ' ' << m.point(v).z() << '\n';
  for (auto f : m.faces()) {
    out << m.degree(f);
    for (auto v : m.vertices_around_face(m.halfedge(f))) out << ' ' << v.idx();
    out << '\n';
  }
  if (!out) throw mrf::Error(path + ": cannot write");
}

struct Outcome {
  double noised_rough = 0, clean_smooth = 0, roughness_s = 0, label_s = 0;
};

Outcome run(const SurfaceMesh& clean, double amplitude, std::uint64_t seed, const std::string& write_to) {
  SurfaceMesh m = clean;
  const std::size_t n = m.number_of_vertices();
  std::vector<double> xs;
  for (auto v : m.vertices()) xs.push_back(m.point(v).x());
  std::vector<double> sorted = xs;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const double median = sorted[n / 2];
  const double a = amplitude * mrf::mesh::mean_edge_length(clean);
  const std::vector<Eigen::Vector3d> normal = vertex_normals(clean);
  mrf::SplitMix64 rng(seed);
  std::vector<bool> noised(n);
  for (auto v : m.vertices()) {
    const double d = a * (2.0 * rng.uniform() - 1.0);
    noised[v.idx()] = xs[v.idx()] > median;
    if (!noised[v.idx()]) continue;
    const Eigen::Vector3d p = position(m, v) + d * normal[v.idx()];
    m.point(v) = mrf::mesh::Point(p.x(), p.y(), p.z());
  }
  if (!write_to.empty()) write_off(write_to, m);

  Outcome out;
  auto t0 = std::chrono::steady_clock::now();
  mrf::mesh::AttributeReport report;
  const Eigen::VectorXd r = mrf::mesh::compute_attribute(m, mrf::mesh::parse_attribute_spec("roughness"), report);
  out.roughness_s = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  const mrf::SiteGraph graph = mrf::mesh::vertex_site_graph(m, 0);
  mrf::LabelOptions o = mrf::preset_options(mrf::LabelPreset::standard);
  o.labels = 2;
  const mrf::LabelResult res = mrf::label(graph, Eigen::MatrixXd(r), o);
  out.label_s = seconds_since(t0);

  double sum[2] = {0, 0};
  std::size_t count[2] = {0, 0};
  for (std::size_t i = 0; i < n; ++i) sum[res.labels[i]] += r(static_cast<Eigen::Index>(i)), ++count[res.labels[i]];
  const int rough = count[1] > 0 && (count[0] == 0 || sum[1] / count[1] > sum[0] / count[0]) ? 1 : 0;
  std::size_t noisy_n = 0, noisy_hit = 0, clean_n = 0, clean_hit = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (noised[i]) ++noisy_n, noisy_hit += res.labels[i] == rough;
    else ++clean_n, clean_hit += res.labels[i] != rough;
  }
  out.noised_rough = static_cast<double>(noisy_hit) / static_cast<double>(noisy_n);
  out.clean_smooth = static_cast<double>(clean_hit) / static_cast<double>(clean_n);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  bool check = false;
  std::uint64_t seed = 2008;
  std::string write_dir;
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--check") check = true;
    else if (arg == "--seed" && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
    else if (arg == "--write" && i + 1 < argc) write_dir = argv[++i];
    else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "usage: bench_roughness_localisation [--check] [--seed S] [--write DIR] [MESH...]\n");
      return 2;
    } else meshes.push_back(arg);
  }
  if (meshes.empty())
    for (const char* name : {"lion-head.off", "bunny00.off", "armadillo.off"})
      meshes.push_back(std::string(MESHMRF_DATA_DIR) + "/" + name);

  bool ok = true;
  std::printf("%-16s %8s %5s %14s %14s %11s %9s\n", "mesh", "vertices", "a", "noised rough", "clean smooth",
              "roughness s", "label s");
  try {
    for (const std::string& path : meshes) {
      const mrf::mesh::MeshInput in = mrf::mesh::read_mesh(path);
      const std::string name = std::filesystem::path(path).stem().string();
      for (const double a : {0.3, 1.0}) {
        std::string out_path;
        if (!write_dir.empty()) out_path = write_dir + "/" + name + "-a" + (a == 1.0 ? "1" : "0.3") + ".off";
        const Outcome o = run(in.mesh, a, seed, out_path);
        std::printf("%-16s %8zu %5.1f %14.4f %14.4f %11.3f %9.3f\n", name.c_str(), in.mesh.number_of_vertices(), a,
                    o.noised_rough, o.clean_smooth, o.roughness_s, o.label_s);
        std::fflush(stdout);
        ok = ok && o.noised_rough >= 0.95 && o.clean_smooth >= 0.95;
      }
    }
  } catch (const mrf::Error& e) {
    std::fprintf(stderr, "bench_roughness_localisation: error: %s\n", e.what());
    return 2;
  }
  if (check && !ok) {
    std::printf("FAIL: a share is below 0.95\n");
    return 1;
  }
  return 0;
}
