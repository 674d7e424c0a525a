// SPDX-License-Identifier: GPL-3.0-or-later
#include "mrf/mesh/roughness.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "estimators.hpp"
#include "mesh_arrays.hpp"
#include "mrf/error.hpp"
#include "threads.hpp"

namespace mrf::mesh {
namespace {

using Tensor = std::array<double, 6>;  // symmetric 3 × 3: xx xy xz yy yz zz

struct alignas(128) Scratch {
  std::vector<std::uint32_t> stamp, queue;
  std::vector<std::pair<double, double>> items;  // (D, area) of the window
  char pad[64];
};

// Barycentric vertex areas A (Σ over incident faces of area / #corners), internal order.
std::vector<double> vertex_areas(const detail::MeshArrays& m) {
  std::vector<double> area(m.nv, 0.0);
  for (std::uint32_t f = 0; f < m.nf; ++f) {
    const std::uint32_t b = m.face_begin[f], e = m.face_begin[f + 1];
    const double share = m.face_area[f] / static_cast<double>(e - b);
    for (std::uint32_t k = b; k < e; ++k) area[m.corners[k].vertex] += share;
  }
  return area;
}

// T(v) = 1/A(v) Σ_{e ∋ v} β(e) |e|/2 ê êᵀ, indexed by original vertex.
std::vector<Tensor> cell_tensors(const detail::MeshArrays& m) {
  const std::vector<double> area = vertex_areas(m);
  std::vector<Tensor> t(m.nv, Tensor{});
  for (const detail::EdgeRecord& e : m.edges) {
    const double w = 0.5 * e.length;
    for (const std::uint32_t v : e.vertex)
      for (int j = 0; j < 6; ++j) t[v][j] += w * e.tensor[j];
  }
  std::vector<Tensor> out(m.nv, Tensor{});
  for (std::uint32_t i = 0; i < m.nv; ++i) {
    if (!(area[i] > 0.0)) continue;
    for (int j = 0; j < 6; ++j) out[m.original_vertex[i]][j] = t[i][j] / area[i];
  }
  return out;
}

// Tangential part of the ball tensor, κmax t₁t₁ᵀ + κmin t₂t₂ᵀ, indexed by original vertex.
std::vector<Tensor> ball_tensors(const detail::MeshArrays& m, double r, unsigned threads,
                                 std::vector<std::string>* warnings) {
  const CurvatureResult c = detail::normal_cycle_on(m, r, threads);
  if (warnings) *warnings = c.warnings;
  std::vector<Tensor> out(m.nv, Tensor{});
  for (std::size_t v = 0; v < m.nv; ++v) {
    const auto i = static_cast<Eigen::Index>(v);
    // dir_min is the eigenvector of κmax and dir_max that of κmin (see normal_cycle_curvature.hpp).
    const Eigen::Vector3d a = c.dir_min.row(i).transpose(), b = c.dir_max.row(i).transpose();
    const Eigen::Matrix3d t = c.kappa_max(i) * a * a.transpose() + c.kappa_min(i) * b * b.transpose();
    out[v] = {t(0, 0), t(0, 1), t(0, 2), t(1, 1), t(1, 2), t(2, 2)};
  }
  return out;
}

double frobenius(const Tensor& t) {
  return std::sqrt(t[0] * t[0] + t[3] * t[3] + t[5] * t[5] + 2.0 * (t[1] * t[1] + t[2] * t[2] + t[4] * t[4]));
}

}  // namespace

RoughnessResult roughness(const SurfaceMesh& mesh, const RoughnessOptions& o) {
  for (const double x : {o.window, o.curvature_radius})
    if (!std::isfinite(x) || x < 0.0)
      throw Error("roughness: window and curvature radius must be finite numbers >= 0, got " + std::to_string(x));
  detail::check_mesh(mesh, "roughness");
  const auto stage = [&](std::string_view s) {
    if (o.on_stage) o.on_stage(s);
  };
  stage("Taubin smoothing");
  const SurfaceMesh smooth = taubin_smooth(mesh, o.smoothing);
  const detail::MeshArrays m = detail::build_mesh_arrays(mesh);
  const std::size_t n = m.nv;
  RoughnessResult res;
  res.roughness = Eigen::VectorXd::Zero(n);
  res.difference = Eigen::VectorXd::Zero(n);
  if (n == 0) return res;
  if ((o.window > 0.0 || o.curvature_radius > 0.0) && !(m.bbox_max_side > 0.0))
    throw Error("roughness: the mesh bounding box is a single point");

  std::vector<Tensor> t, ts;
  stage("curvature tensors");
  {
    const detail::MeshArrays ms = detail::build_mesh_arrays(smooth);
    if (o.curvature_radius > 0.0) {
      // Both on the radius of the original mesh, so that S is probed at the same scale.
      t = ball_tensors(m, o.curvature_radius * m.bbox_max_side, o.threads, &res.warnings);
      ts = ball_tensors(ms, o.curvature_radius * m.bbox_max_side, o.threads, nullptr);
    } else {
      t = cell_tensors(m);
      ts = cell_tensors(ms);
    }
  }
  // D(v) = ‖T − T_s‖_F / max(‖T_s‖_F, ε); ε scales like a curvature, so D is scale-free.
  const double eps = m.mean_edge_length > 0.0 ? 1e-6 / m.mean_edge_length : INFINITY;
  for (std::size_t v = 0; v < n; ++v) {
    Tensor d;
    for (int j = 0; j < 6; ++j) d[j] = t[v][j] - ts[v][j];
    res.difference(static_cast<Eigen::Index>(v)) = frobenius(d) / std::max(frobenius(ts[v]), eps);
  }

  stage("window median");
  const std::vector<double> area = vertex_areas(m);
  std::vector<double> diff(n);  // D in internal order
  for (std::uint32_t i = 0; i < n; ++i) diff[i] = res.difference(m.original_vertex[i]);

  const double r = o.window * m.bbox_max_side;
  res.window_radius = r;
  const double r2 = r * r;
  const unsigned nt = static_cast<unsigned>(mrf::detail::worker_count(o.threads, n));
  std::vector<Scratch> scratch(nt);
  mrf::detail::for_chunks(n, detail::vertex_chunk, nt, [&](std::size_t begin, std::size_t end, std::size_t, std::size_t worker) {
    Scratch& s = scratch[worker];
    if (s.stamp.empty()) s.stamp.assign(n, 0);
    for (std::size_t i = begin; i < end; ++i) {
      const auto v = static_cast<std::uint32_t>(i);
      s.items.assign(1, {diff[v], area[v]});
      if (r > 0.0) {
        const std::uint32_t stamp = v + 1;
        s.queue.assign(1, v);
        s.stamp[v] = stamp;
        for (std::size_t head = 0; head < s.queue.size(); ++head) {
          const std::uint32_t u = s.queue[head];
          for (std::uint32_t k = m.vv_begin[u]; k < m.vv_begin[u + 1]; ++k) {
            const std::uint32_t w = m.vv_vertex[k];
            if (s.stamp[w] == stamp || (m.pos[w] - m.pos[v]).squaredNorm() > r2) continue;
            s.stamp[w] = stamp;
            s.queue.push_back(w);
            s.items.emplace_back(diff[w], area[w]);
          }
        }
      } else {
        for (std::uint32_t k = m.vv_begin[v]; k < m.vv_begin[v + 1]; ++k)
          s.items.emplace_back(diff[m.vv_vertex[k]], area[m.vv_vertex[k]]);
      }
      // Area-weighted (lower) median; equal D values are interchangeable, so the
      // unstable sort does not affect the result.
      std::sort(s.items.begin(), s.items.end());
      double total = 0.0;
      for (const auto& item : s.items) total += item.second;
      double value = 0.0;
      if (total > 0.0) {
        double acc = 0.0;
        for (const auto& [d, a] : s.items) {
          acc += a;
          value = d;
          if (acc >= 0.5 * total) break;
        }
      }
      res.roughness(m.original_vertex[i]) = value;
    }
  });
  return res;
}

}  // namespace mrf::mesh
