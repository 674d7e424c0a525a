// SPDX-License-Identifier: GPL-3.0-or-later
#include "mrf/mesh/normal_cycle_curvature.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Eigenvalues>

#include "estimators.hpp"
#include "mesh_arrays.hpp"
#include "mrf/error.hpp"
#include "mrf/mesh/ball_clip.hpp"
#include "threads.hpp"

namespace mrf::mesh {
namespace detail {
namespace {

struct alignas(128) Scratch {
  std::vector<std::uint32_t> face_stamp, edge_stamp, queue;
  struct VertexDistance {
    std::uint32_t stamp;
    double d2;
  };
  std::vector<VertexDistance> vertex;  // squared distance to the current centre
  char pad[64];                        // keeps the vector headers of two threads apart
};

struct Accumulator {
  double t[6] = {0, 0, 0, 0, 0, 0};
  double area = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();

  void add_edge(const double (&m)[6], double w) {
    for (int i = 0; i < 6; ++i) t[i] += w * m[i];
  }
  void add_face(double a, const Eigen::Vector3d& n) {
    area += a;
    normal += a * n;
  }
};

// Ball query of one centre: every distance is computed once.
struct BallQuery {
  const MeshArrays& m;
  Scratch& s;
  std::uint32_t stamp;
  Eigen::Vector3d c;
  double r, r2;

  double d2(std::uint32_t v) {
    auto& e = s.vertex[v];
    if (e.stamp != stamp) e = {stamp, (m.pos[v] - c).squaredNorm()};
    return e.d2;
  }

  // Exact area of face f inside the ball.
  double face_area(std::uint32_t f) {
    const std::uint32_t b = m.face_begin[f], e = m.face_begin[f + 1];
    bool inside = true;
    for (std::uint32_t k = b; k < e; ++k) inside &= d2(m.corners[k].vertex) <= r2;
    if (inside) return m.face_area[f];
    const Eigen::Vector3d& p0 = m.pos[m.corners[b].vertex];
    double a = 0.0;
    for (std::uint32_t k = b + 1; k + 1 < e; ++k)
      a += triangle_ball_area(p0, m.pos[m.corners[k].vertex], m.pos[m.corners[k + 1].vertex], c, r);
    return a;
  }

  double edge_length(const EdgeRecord& e) {
    if (d2(e.vertex[0]) <= r2 && d2(e.vertex[1]) <= r2) return e.length;
    return segment_ball_length(m.pos[e.vertex[0]], m.pos[e.vertex[1]], c, r);
  }
};

void accumulate_ball(const MeshArrays& m, std::uint32_t v, double r, Scratch& s, Accumulator& acc) {
  BallQuery q{m, s, v + 1, m.pos[v], r, r * r};
  const std::uint32_t stamp = q.stamp;
  s.queue.clear();
  for (std::uint32_t k = m.vf_begin[v]; k < m.vf_begin[v + 1]; ++k) {
    const std::uint32_t f = m.vf_face[k];
    if (s.face_stamp[f] != stamp) {
      s.face_stamp[f] = stamp;
      s.queue.push_back(f);
    }
  }
  for (std::size_t head = 0; head < s.queue.size(); ++head) {
    const std::uint32_t f = s.queue[head];
    acc.add_face(q.face_area(f), m.face_normal[f]);
    for (std::uint32_t k = m.face_begin[f]; k < m.face_begin[f + 1]; ++k) {
      const Corner& corner = m.corners[k];
      if (s.edge_stamp[corner.edge] == stamp) continue;
      s.edge_stamp[corner.edge] = stamp;
      const EdgeRecord& e = m.edges[corner.edge];
      const double len = q.edge_length(e);
      if (len <= 0.0) continue;
      acc.add_edge(e.tensor, len);
      const std::int32_t g = corner.opposite_face;
      if (g >= 0 && s.face_stamp[g] != stamp) {
        s.face_stamp[g] = stamp;
        s.queue.push_back(static_cast<std::uint32_t>(g));
      }
    }
  }
}

void accumulate_ring(const MeshArrays& m, std::uint32_t v, Scratch& s, Accumulator& acc) {
  const std::uint32_t stamp = v + 1;
  for (std::uint32_t i = m.vf_begin[v]; i < m.vf_begin[v + 1]; ++i) {
    const std::uint32_t f = m.vf_face[i];
    acc.add_face(m.face_area[f], m.face_normal[f]);
    for (std::uint32_t k = m.face_begin[f]; k < m.face_begin[f + 1]; ++k) {
      const std::uint32_t ei = m.corners[k].edge;
      if (s.edge_stamp[ei] == stamp) continue;
      s.edge_stamp[ei] = stamp;
      const EdgeRecord& e = m.edges[ei];
      const double w = (e.vertex[0] == v || e.vertex[1] == v) ? 1.0 : 0.5;
      acc.add_edge(e.tensor, w * e.length);
    }
  }
}

}  // namespace

CurvatureResult normal_cycle_on(const MeshArrays& m, double abs_radius, unsigned threads) {
  const std::size_t n = m.nv;
  CurvatureResult res = CurvatureResult::zeros(n, abs_radius);
  const unsigned nt = static_cast<unsigned>(mrf::detail::worker_count(threads, n));
  std::vector<Scratch> scratch(nt);
  std::atomic<std::size_t> empty{0};

  mrf::detail::for_chunks(n, vertex_chunk, nt, [&](std::size_t begin, std::size_t end, std::size_t, std::size_t worker) {
    Scratch& s = scratch[worker];
    if (s.edge_stamp.empty()) {
      s.edge_stamp.assign(m.ne, 0);
      s.face_stamp.assign(m.nf, 0);
      if (abs_radius > 0.0) s.vertex.assign(m.nv, {0, 0.0});
    }
    std::size_t local_empty = 0;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    for (std::size_t i = begin; i < end; ++i) {
      const auto v = static_cast<std::uint32_t>(i);
      const Eigen::Index out = m.original_vertex[i];
      Accumulator acc;
      if (abs_radius > 0.0)
        accumulate_ball(m, v, abs_radius, s, acc);
      else
        accumulate_ring(m, v, s, acc);
      if (!(acc.area > 0.0)) {
        ++local_empty;
        continue;
      }
      Eigen::Matrix3d t;
      const double inv = 1.0 / acc.area;
      t << acc.t[0], acc.t[1], acc.t[2], acc.t[1], acc.t[3], acc.t[4], acc.t[2], acc.t[4], acc.t[5];
      t *= inv;
      solver.compute(t);
      const Eigen::Vector3d& lambda = solver.eigenvalues();  // ascending
      const Eigen::Matrix3d& vec = solver.eigenvectors();
      const double nn = acc.normal.norm();
      int in = 0;
      if (nn > 0.0) {
        const Eigen::Vector3d nrm = acc.normal / nn;
        double best = -1.0;
        for (int j = 0; j < 3; ++j) {
          const double d = std::abs(vec.col(j).dot(nrm));
          if (d > best) best = d, in = j;
        }
        res.normal.row(out) = nrm.transpose();
      } else {
        double best = INFINITY;
        for (int j = 0; j < 3; ++j)
          if (std::abs(lambda(j)) < best) best = std::abs(lambda(j)), in = j;
      }
      const int lo = in == 0 ? 1 : 0;           // smaller tangential eigenvalue
      const int hi = in == 2 ? 1 : 2;           // larger tangential eigenvalue
      res.kappa_max(out) = lambda(hi);
      res.kappa_min(out) = lambda(lo);
      res.dir_max.row(out) = vec.col(lo).transpose();  // swapped: see header
      res.dir_min.row(out) = vec.col(hi).transpose();
    }
    empty += local_empty;
  });

  if (empty > 0)
    res.warnings.push_back(std::to_string(empty.load()) +
                           " vertices have no incident face area and got curvature 0");
  res.finish_derived();
  return res;
}

}  // namespace detail

CurvatureResult normal_cycle_curvature(const SurfaceMesh& mesh, const NormalCycleOptions& options) {
  if (!std::isfinite(options.radius) || options.radius < 0.0)
    throw Error("normal_cycle_curvature: radius must be a finite number >= 0, got " +
                std::to_string(options.radius));
  detail::check_mesh(mesh, "normal_cycle_curvature");
  const detail::MeshArrays m = detail::build_mesh_arrays(mesh);
  double r = 0.0;
  if (options.radius > 0.0) {
    r = options.radius * m.bbox_max_side;
    if (!(r > 0.0)) throw Error("normal_cycle_curvature: the mesh bounding box is a single point");
  }
  CurvatureResult res = detail::normal_cycle_on(m, r, options.threads);
  if (r > 0.0 && r < options.small_radius_edges * m.mean_edge_length) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "curvature radius r = %.4g (p = %.6g) is below %.3g mean edge lengths (%.4g; mean edge length "
                  "%.4g): the neighbourhood is barely larger than the 1-ring",
                  r, options.radius, options.small_radius_edges, options.small_radius_edges * m.mean_edge_length,
                  m.mean_edge_length);
    res.warnings.insert(res.warnings.begin(), buf);
  }
  return res;
}

}  // namespace mrf::mesh
