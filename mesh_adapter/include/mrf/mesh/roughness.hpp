// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file roughness.hpp
/// Roughness after Lavoué 2007 ("A roughness measure for 3D mesh visual
/// masking"): curvature of the mesh against curvature of a smoothed copy,
/// aggregated over local windows. See docs/attributes.md for what of the paper
/// is reproduced and what was chosen here.
///
/// As implemented:
///   1. S = taubin_smooth(M, smoothing)                       (same connectivity)
///   2. T(v), T_s(v): normal-cycle curvature tensors of v on M and on S. With
///      curvature_radius = 0 (default) the tensor of the barycentric cell of v,
///        T(v) = 1/A(v) · Σ_{e ∋ v} β(e) (|e|/2) ê êᵀ ,
///      β(e) the signed dihedral angle of edge e, ê its unit direction, the sum
///      over the edges incident to v (each meets the cell over half its length);
///      it depends on the 1-ring of v only. With curvature_radius = p > 0 the
///      tangential part κmax t₁t₁ᵀ + κmin t₂t₂ᵀ of the ball tensor of
///      normal_cycle_curvature (radius p · L).
///   3. D(v) = ‖T(v) − T_s(v)‖_F / max(‖T_s(v)‖_F, ε),  ε = 10⁻⁶ / ē
///      (relative change of the curvature tensor under smoothing; ē the mean
///      edge length, so that a surface flat to rounding gives D = 0)
///   4. R(v) = area-weighted median of D over the window W(v): the smallest
///      D(u), u ∈ W(v), such that the vertices of W(v) with D ≤ D(u) hold at
///      least half of Σ_{u ∈ W(v)} A(u).
/// A(u) the barycentric vertex area (Σ over incident faces of area/#corners),
/// W(v) the window: v and its 1-ring neighbours when window = 0, otherwise the
/// vertices reached from v through edges whose endpoints lie within
/// r = window · L of v (L the largest bounding-box side).
/// R and D are dimensionless and do not change when the mesh is scaled;
/// R ≥ 0, about 0 where smoothing leaves the curvature in place, about 1 and
/// more where noise dominates it (D is unbounded above).

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "mrf/mesh/surface_mesh.hpp"
#include "mrf/mesh/taubin_smoothing.hpp"

namespace mrf::mesh {

struct RoughnessOptions {
  /// Window radius as a fraction p of the largest bounding-box side; 0 = 1-ring window.
  double window = 0.0;
  /// Radius fraction of the curvature tensors; 0 = barycentric-cell tensor
  /// (support: the 1-ring, most sensitive to noise and least blurred).
  double curvature_radius = 0.0;
  /// The low-pass filter producing the smooth reference.
  TaubinOptions smoothing = {};
  /// Worker threads; 0 = all cores. The result does not depend on it.
  unsigned threads = 0;
  /// Called when a step starts ("Taubin smoothing", "curvature tensors",
  /// "window median"), for progress; may be empty.
  std::function<void(std::string_view step)> on_stage;
};

struct RoughnessResult {
  Eigen::VectorXd roughness;   ///< #V, R(v) ≥ 0 (dimensionless)
  Eigen::VectorXd difference;  ///< #V, D(v) ≥ 0, before windowing
  double window_radius = 0.0;  ///< absolute window radius; 0 = 1-ring window
  std::vector<std::string> warnings;
};

/// Roughness of the #V vertices of `mesh`: R(v) = weighted median over the
/// window W(v) of D(u) = ‖T(u) − T_s(u)‖_F / max(‖T_s(u)‖_F, ε), T and T_s the
/// normal-cycle curvature tensors of the mesh and of its Taubin-smoothed copy
/// (formulas and definitions in the file comment above). Isolated vertices
/// get 0.
/// \throws mrf::Error on window or curvature_radius < 0 or not finite, bad
///         smoothing options (see taubin_smooth), or a mesh with removed elements
RoughnessResult roughness(const SurfaceMesh& mesh, const RoughnessOptions& options = {});

}  // namespace mrf::mesh
