// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file taubin_smoothing.hpp
/// Taubin λ|μ smoothing (Taubin 1995), a low-pass filter without shrinkage.
///
/// One iteration applies two umbrella (uniform-weight Laplacian) steps,
///   p ← p + λ Δp,  then  p ← p + μ Δp,   Δp_i = (1/|N(i)|) Σ_{j ∈ N(i)} (p_j − p_i),
/// with λ > 0 > μ and |μ| > λ; the pass-band frequency is k_PB = 1/λ + 1/μ.
/// N(i) are the edge neighbours of i; for a border vertex only its border
/// neighbours (the border curve is smoothed as a curve); isolated vertices and
/// vertices with a single border neighbour stay put.

#include "mrf/mesh/surface_mesh.hpp"

namespace mrf::mesh {

struct TaubinOptions {
  /// Number of λ|μ iterations.
  int iterations = 10;
  /// Shrinking step λ (0 < λ < 1).
  double lambda = 0.6307;
  /// Inflating step μ (μ < −λ); the defaults give k_PB ≈ 0.1.
  double mu = -0.6732;
};

/// A copy of `mesh` with smoothed vertex positions (same connectivity and indices).
/// \throws mrf::Error if iterations < 0, not (0 < λ < 1 and μ < −λ), or the mesh has removed elements
SurfaceMesh taubin_smooth(const SurfaceMesh& mesh, const TaubinOptions& options = {});

}  // namespace mrf::mesh
