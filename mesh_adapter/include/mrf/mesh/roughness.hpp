// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file roughness.hpp
/// Roughness after Lavoué 2007 ("A roughness measure for 3D mesh visual
/// masking"): the mesh against a smoothed copy of it, aggregated over local
/// windows. See docs/attributes.md for what of the paper
/// is reproduced and what was chosen here.
///
/// As implemented:
///   1. S = taubin_smooth(M, smoothing), one λ|μ iteration by default
///      (same connectivity)
///   2. D(v) = |(p(v) − p_S(v)) · n_S(v)| / ē
///      (the normal part of the displacement of v under smoothing, in mean edge
///      lengths ē of M; n_S(v) the area-weighted vertex normal of S)
///   3. R(v) = area-weighted median of D over the window W(v): the smallest
///      D(u), u ∈ W(v), such that the vertices of W(v) with D ≤ D(u) hold at
///      least half of Σ_{u ∈ W(v)} A(u).
/// A(u) the barycentric vertex area (Σ over incident faces of area/#corners),
/// W(v) the window: v and the vertices at most two edges away (its 2-ring) when
/// window = 0, otherwise the vertices reached from v through edges whose
/// endpoints lie within r = window · L of v (L the largest bounding-box side).
/// R and D are dimensionless and do not change when the mesh is scaled;
/// R ≥ 0, about 0 on a surface that the sampling resolves, and about a/2 where
/// the vertices are moved along the normal by a · ē · U(−1, 1) (the median of
/// |U| is 1/2).

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "mrf/mesh/surface_mesh.hpp"
#include "mrf/mesh/taubin_smoothing.hpp"

namespace mrf::mesh {

struct RoughnessOptions {
  /// Window radius as a fraction p of the largest bounding-box side; 0 = 2-ring window.
  double window = 0.0;
  /// The low-pass filter producing the smooth reference. One iteration keeps
  /// in S the shape that the sampling resolves and removes the noise of single
  /// vertices; more iterations take real detail away with it.
  TaubinOptions smoothing = {.iterations = 1};
  /// Worker threads; 0 = all cores. The result does not depend on it.
  unsigned threads = 0;
  /// Called when a step starts ("Taubin smoothing", "normal displacement",
  /// "window median"), for progress; may be empty.
  std::function<void(std::string_view step)> on_stage;
};

struct RoughnessResult {
  Eigen::VectorXd roughness;   ///< #V, R(v) ≥ 0 (dimensionless)
  Eigen::VectorXd difference;  ///< #V, D(v) ≥ 0, before windowing
  double window_radius = 0.0;  ///< absolute window radius; 0 = 2-ring window
  std::vector<std::string> warnings;
};

/// Roughness of the #V vertices of `mesh`: R(v) = area-weighted median over the
/// window W(v) of D(u) = |(p(u) − p_S(u)) · n_S(u)| / ē, the normal displacement
/// of u under Taubin smoothing in mean edge lengths (formulas and definitions in
/// the file comment above). Isolated vertices get 0.
/// \throws mrf::Error on window < 0 or not finite, bad
///         smoothing options (see taubin_smooth), or a mesh with removed elements
RoughnessResult roughness(const SurfaceMesh& mesh, const RoughnessOptions& options = {});

}  // namespace mrf::mesh
