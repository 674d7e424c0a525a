// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file ball_clip.hpp
/// Exact clipping of segments and triangles to a ball, the measure of the
/// neighbourhoods B(v, r) of the normal-cycle curvature tensor.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mrf::mesh {

namespace detail {

/// The part [t0, t1] ⊂ [0, 1] of the segment a + t d (t ∈ [0, 1]) inside the
/// ball (or disc) |x|² ≤ r2 around the origin: t0 ≤ t1 are clamped roots of
/// |a + t d|² = r2. False when the part is empty or d = 0.
template <class Vector>
bool clip_segment(const Vector& a, const Vector& d, double r2, double& t0, double& t1) {
  const double dd = d.squaredNorm();
  if (dd <= 0.0) return false;
  const double half_b = a.dot(d);
  const double disc = half_b * half_b - dd * (a.squaredNorm() - r2);
  if (disc <= 0.0) return false;
  const double s = std::sqrt(disc);
  t0 = std::max(0.0, (-half_b - s) / dd);
  t1 = std::min(1.0, (-half_b + s) / dd);
  return t1 > t0;
}

}  // namespace detail

/// Length of the part of segment [a, b] inside the closed ball of centre c and
/// radius r:
///   |[a, b] ∩ B(c, r)| = |b − a| · max(0, min(1, t₁) − max(0, t₀)),
/// where t₀ ≤ t₁ are the roots of |a + t (b − a) − c|² = r². 0 when the line
/// misses the ball or the segment is degenerate.
inline double segment_ball_length(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c, double r) {
  double t0 = 0.0, t1 = 0.0;
  const Eigen::Vector3d d = b - a;
  return detail::clip_segment(Eigen::Vector3d(a - c), d, r * r, t0, t1) ? (t1 - t0) * d.norm() : 0.0;
}

namespace detail {

/// Signed area of the 2D triangle (O, p, q) intersected with the disc of
/// radius R centred at the origin O (the classic polygon–circle decomposition:
/// straight pieces inside the disc, circular sectors outside).
inline double origin_triangle_disc_area(const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                                        double R) {
  const auto cross = [](const Eigen::Vector2d& x, const Eigen::Vector2d& y) {
    return x.x() * y.y() - x.y() * y.x();
  };
  const auto sector = [&](const Eigen::Vector2d& x, const Eigen::Vector2d& y) {
    return 0.5 * R * R * std::atan2(cross(x, y), x.dot(y));
  };
  const Eigen::Vector2d d = q - p;
  double t0 = 0.0, t1 = 0.0;
  if (!clip_segment(p, d, R * R, t0, t1)) return sector(p, q);  // p = q: sector 0
  const Eigen::Vector2d u = p + t0 * d;
  const Eigen::Vector2d w = p + t1 * d;
  return (t0 > 0.0 ? sector(p, u) : 0.0) + 0.5 * cross(u, w) + (t1 < 1.0 ? sector(w, q) : 0.0);
}

/// Area of the 2D counter-clockwise triangle (p0, p1, p2) inside the disc of
/// radius R centred at the origin, by the boundary of the intersection: the
/// parts of the edges inside the disc (½ p × q each) and the arcs of the circle
/// between an exit point and the next entry point (½ R² θ each). Valid only
/// when every edge is shorter than R: then no arc can reach angle π and
/// θ = atan2(w × u, w · u) needs one call per arc.
inline double small_triangle_disc_area(const Eigen::Vector2d (&p)[3], double R) {
  const auto cross = [](const Eigen::Vector2d& x, const Eigen::Vector2d& y) {
    return x.x() * y.y() - x.y() * y.x();
  };
  Eigen::Vector2d u[3], w[3];
  bool has[3] = {false, false, false}, entry[3] = {false, false, false}, exit[3] = {false, false, false};
  const double R2 = R * R;
  double area = 0.0;
  int pieces = 0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d& a = p[k];
    const Eigen::Vector2d d = p[(k + 1) % 3] - a;
    double t0 = 0.0, t1 = 0.0;
    if (!clip_segment(a, d, R2, t0, t1)) continue;
    u[k] = a + t0 * d;
    w[k] = a + t1 * d;
    has[k] = true;
    entry[k] = t0 > 0.0;
    exit[k] = t1 < 1.0;
    area += 0.5 * cross(u[k], w[k]);
    ++pieces;
  }
  if (pieces == 0) return 0.0;  // a disc inside the triangle would need edges longer than R
  for (int k = 0; k < 3; ++k) {
    if (!has[k] || !exit[k]) continue;
    int j = (k + 1) % 3;
    while (!has[j]) j = (j + 1) % 3;  // the next piece, possibly k itself
    if (!entry[j]) continue;          // cannot happen geometrically; be safe
    area += 0.5 * R2 * std::atan2(cross(w[k], u[j]), w[k].dot(u[j]));
  }
  return area;
}

}  // namespace detail

/// Area of triangle (a, b, c) inside the closed ball of centre o and radius r.
/// The ball cuts the triangle's plane in a disc of centre o' (projection of o)
/// and radius ρ = sqrt(r² − d²), d the distance from o to the plane; the area
/// is |Σ_edges area((o', p, q) ∩ disc)| with signed pieces, which is exact.
/// 0 for a degenerate triangle or when the plane misses the ball.
inline double triangle_ball_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const Eigen::Vector3d& c, const Eigen::Vector3d& o, double r) {
  const Eigen::Vector3d ab = b - a;
  Eigen::Vector3d n = ab.cross(c - a);
  const double nn = n.norm();
  const double lab = ab.norm();
  if (nn <= 0.0 || lab <= 0.0) return 0.0;
  n /= nn;
  const double dist = (o - a).dot(n);
  const double rho2 = r * r - dist * dist;
  if (rho2 <= 0.0) return 0.0;
  const Eigen::Vector3d op = o - dist * n;  // centre of the disc
  const Eigen::Vector3d e1 = ab / lab;
  const Eigen::Vector3d e2 = n.cross(e1);
  const auto project = [&](const Eigen::Vector3d& x) {
    const Eigen::Vector3d y = x - op;
    return Eigen::Vector2d(y.dot(e1), y.dot(e2));
  };
  const Eigen::Vector2d pa = project(a), pb = project(b), pc = project(c);
  const double R = std::sqrt(rho2);
  const double longest2 = std::max({lab * lab, (c - b).squaredNorm(), (c - a).squaredNorm()});
  if (longest2 < rho2) {
    const Eigen::Vector2d pts[3] = {pa, pb, pc};
    return std::clamp(detail::small_triangle_disc_area(pts, R), 0.0, 0.5 * nn);
  }
  const double s = detail::origin_triangle_disc_area(pa, pb, R) +
                   detail::origin_triangle_disc_area(pb, pc, R) +
                   detail::origin_triangle_disc_area(pc, pa, R);
  return std::min(std::abs(s), 0.5 * nn);
}

}  // namespace mrf::mesh
