// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED 1  // Monge_via_jet_fitting's default SVD traits need it
#endif
#include "mrf/mesh/jet_curvature.hpp"

#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include <CGAL/Monge_via_jet_fitting.h>

#include "mesh_arrays.hpp"
#include "mrf/error.hpp"
#include "threads.hpp"

namespace mrf::mesh {
namespace {

using Fitting = CGAL::Monge_via_jet_fitting<Kernel>;

struct alignas(128) Scratch {
  std::vector<std::uint32_t> stamp, queue;
  std::vector<Point> points;
  char pad[64];
};

// Gathers the neighbourhood of v into s.queue (internal indices, v first).
void gather(const detail::MeshArrays& m, std::uint32_t v, int rings, double r, std::size_t min_points,
            Scratch& s) {
  const std::uint32_t stamp = v + 1;
  s.queue.clear();
  s.queue.push_back(v);
  s.stamp[v] = stamp;
  const double r2 = r * r;
  std::size_t ring_begin = 0;
  // Ball mode first, then ring mode (or growth when too few points).
  if (r > 0.0) {
    for (std::size_t head = 0; head < s.queue.size(); ++head) {
      const std::uint32_t u = s.queue[head];
      for (std::uint32_t k = m.vv_begin[u]; k < m.vv_begin[u + 1]; ++k) {
        const std::uint32_t w = m.vv_vertex[k];
        if (s.stamp[w] == stamp || (m.pos[w] - m.pos[v]).squaredNorm() > r2) continue;
        s.stamp[w] = stamp;
        s.queue.push_back(w);
      }
    }
    if (s.queue.size() >= min_points) return;
    rings = 0;  // grow by rings from the whole gathered set
  }
  for (int ring = 0;; ++ring) {
    const std::size_t ring_end = s.queue.size();
    if (ring >= rings && s.queue.size() >= min_points) return;
    for (std::size_t i = ring_begin; i < ring_end; ++i) {
      const std::uint32_t u = s.queue[i];
      for (std::uint32_t k = m.vv_begin[u]; k < m.vv_begin[u + 1]; ++k) {
        const std::uint32_t w = m.vv_vertex[k];
        if (s.stamp[w] == stamp) continue;
        s.stamp[w] = stamp;
        s.queue.push_back(w);
      }
    }
    if (s.queue.size() == ring_end) return;  // the component is exhausted
    ring_begin = ring_end;
  }
}

}  // namespace

CurvatureResult jet_curvature(const SurfaceMesh& mesh, const JetCurvatureOptions& options) {
  if (options.rings < 1) throw Error("jet_curvature: rings must be >= 1, got " + std::to_string(options.rings));
  if (!std::isfinite(options.radius) || options.radius < 0.0)
    throw Error("jet_curvature: radius must be a finite number >= 0, got " + std::to_string(options.radius));
  if (options.degree < 2 || options.degree > 4)
    throw Error("jet_curvature: degree must be in [2, 4], got " + std::to_string(options.degree));
  detail::check_mesh(mesh, "jet_curvature");
  const detail::MeshArrays m = detail::build_mesh_arrays(mesh, false);
  const double r = options.radius * m.bbox_max_side;
  if (options.radius > 0.0 && !(r > 0.0)) throw Error("jet_curvature: the mesh bounding box is a single point");
  const std::size_t d = static_cast<std::size_t>(options.degree);
  const std::size_t min_points = (d + 1) * (d + 2) / 2;

  const std::size_t n = m.nv;
  CurvatureResult res = CurvatureResult::zeros(n, r);
  const unsigned nt = static_cast<unsigned>(mrf::detail::worker_count(options.threads, n));
  std::vector<Scratch> scratch(nt);
  std::atomic<std::size_t> failed{0};

  mrf::detail::for_chunks(n, detail::vertex_chunk, nt, [&](std::size_t begin, std::size_t end, std::size_t, std::size_t worker) {
    Scratch& s = scratch[worker];
    if (s.stamp.empty()) s.stamp.assign(n, 0);
    std::size_t local_failed = 0;
    Fitting fitting;
    for (std::size_t i = begin; i < end; ++i) {
      const auto v = static_cast<std::uint32_t>(i);
      const Eigen::Index out = m.original_vertex[i];
      const Eigen::Vector3d nrm = detail::vertex_normal(m, v);
      if (nrm.squaredNorm() == 0.0) {
        ++local_failed;
        continue;
      }
      gather(m, v, options.rings, r, min_points, s);
      if (s.queue.size() < min_points) {
        ++local_failed;
        continue;
      }
      s.points.clear();
      for (std::uint32_t u : s.queue) s.points.emplace_back(m.pos[u].x(), m.pos[u].y(), m.pos[u].z());
      Fitting::Monge_form monge = fitting(s.points.begin(), s.points.end(), d, 2);
      monge.comply_wrt_given_normal(Kernel::Vector_3(-nrm.x(), -nrm.y(), -nrm.z()));
      const double k1 = monge.principal_curvatures(0), k2 = monge.principal_curvatures(1);
      if (!std::isfinite(k1) || !std::isfinite(k2)) {
        ++local_failed;
        continue;
      }
      res.kappa_max(out) = k1;
      res.kappa_min(out) = k2;
      const auto d1 = monge.maximal_principal_direction(), d2 = monge.minimal_principal_direction();
      res.dir_max.row(out) << d1.x(), d1.y(), d1.z();
      res.dir_min.row(out) << d2.x(), d2.y(), d2.z();
      res.normal.row(out) = nrm.transpose();
    }
    failed += local_failed;
  });
  if (failed > 0)
    res.warnings.push_back(std::to_string(failed.load()) +
                           " vertices have no incident face or too few neighbours for the jet and got curvature 0");
  res.finish_derived();
  return res;
}

}  // namespace mrf::mesh
