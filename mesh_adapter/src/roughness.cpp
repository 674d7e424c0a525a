// SPDX-License-Identifier: GPL-3.0-or-later
#include "mrf/mesh/roughness.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "mesh_arrays.hpp"
#include "mrf/error.hpp"
#include "threads.hpp"

namespace mrf::mesh {
namespace {

// The default window: v and the vertices at most this many edges away.
constexpr int window_rings = 2;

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

}  // namespace

RoughnessResult roughness(const SurfaceMesh& mesh, const RoughnessOptions& o) {
  if (!std::isfinite(o.window) || o.window < 0.0)
    throw Error("roughness: the window must be a finite number >= 0, got " + std::to_string(o.window));
  detail::check_mesh(mesh, "roughness");
  const auto stage = [&](std::string_view s) {
    if (o.on_stage) o.on_stage(s);
  };
  stage("Taubin smoothing");
  const SurfaceMesh smooth = taubin_smooth(mesh, o.smoothing);
  const detail::MeshArrays m = detail::build_mesh_arrays(mesh, false);
  const std::size_t n = m.nv;
  RoughnessResult res;
  res.roughness = Eigen::VectorXd::Zero(n);
  res.difference = Eigen::VectorXd::Zero(n);
  if (n == 0) return res;
  if (o.window > 0.0 && !(m.bbox_max_side > 0.0)) throw Error("roughness: the mesh bounding box is a single point");

  // D(v) = |(p(v) − p_S(v)) · n_S(v)| / ē_S: the normal part of what smoothing moves v
  // by, in mean edge lengths of S (those of M grow with the noise). The tangential part
  // is left out: on an irregular triangulation smoothing slides vertices along the
  // surface without changing it.
  stage("normal displacement");
  std::vector<double> diff(n, 0.0), area(n, 0.0);  // D and A_S in internal order
  {
    const detail::MeshArrays ms = detail::build_mesh_arrays(smooth, false);
    const std::vector<double> area_s = vertex_areas(ms);
    const double unit = ms.mean_edge_length > 0.0 ? 1.0 / ms.mean_edge_length : 0.0;
    for (std::uint32_t i = 0; i < ms.nv; ++i) {
      const std::uint32_t v = ms.original_vertex[i], k = m.internal_vertex[v];
      const double d = std::abs((m.pos[k] - ms.pos[i]).dot(detail::vertex_normal(ms, i))) * unit;
      diff[k] = d;
      area[k] = area_s[i];
      res.difference(v) = d;
    }
  }

  stage("window median");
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
      // Breadth-first from v: the queue holds the rings of v in order; level_end
      // is where the ring `depth` ends in it.
      const std::uint32_t stamp = v + 1;
      s.queue.assign(1, v);
      s.stamp[v] = stamp;
      std::size_t level_end = 1;
      int depth = 0;
      for (std::size_t head = 0; head < s.queue.size(); ++head) {
        if (head == level_end) ++depth, level_end = s.queue.size();
        if (r == 0.0 && depth == window_rings) break;
        const std::uint32_t u = s.queue[head];
        for (std::uint32_t k = m.vv_begin[u]; k < m.vv_begin[u + 1]; ++k) {
          const std::uint32_t w = m.vv_vertex[k];
          if (s.stamp[w] == stamp || (r > 0.0 && (m.pos[w] - m.pos[v]).squaredNorm() > r2)) continue;
          s.stamp[w] = stamp;
          s.queue.push_back(w);
          s.items.emplace_back(diff[w], area[w]);
        }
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
