// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file shape_diameter.hpp
/// The shape diameter function (SDF) of the faces of a triangle mesh (Shapira,
/// Shamir, Cohen-Or, "Consistent mesh partitioning and skeletonisation using
/// the shape diameter function", The Visual Computer 2008), with the
/// definition of CGAL's `sdf_values`, its rays cast by Intel Embree.
///
/// For a face f with centroid c and inward unit normal n, ray i of N
/// (i = 0 … N−1) leaves c in the direction
///     d_i = cos(α/2) n + sin(α/2) ρ_i (cos φ_i u + sin φ_i v),
///     ρ_i = i / N,  φ_i = i π (3 − √5)   (Vogel's spiral on the unit disk),
/// α the cone's opening angle and (u, v) the basis of the plane ⊥ n that
/// CGAL's Plane_3::base1/base2 give. A ray counts when the first face it
/// meets between 10⁻⁵ and 1 times the bounding box's diagonal from c (the
/// lower bound skips f itself) is met from its inner side (d · n_hit > 0,
/// outward n_hit); its length is the distance to that hit. Of the counted lengths, those farther than
/// `outlier_mads` median absolute deviations from their median are dropped;
/// the SDF of f is the mean of the rest. A face with no counted ray (or a
/// degenerate face, which casts none and cannot be hit) has no value.
/// Postprocessing is that of CGAL's `sdf_values_postprocessing` (without its
/// per-face std::map, which made it cost more than the rays): a face without
/// a value takes its edge neighbours' mean, then a bilateral smoothing over
/// the faces within w = ⌊√(#F/2000)⌋ + 1 edge steps (at most max_window),
/// then the values are
/// mapped linearly to [0, 1] (shape_diameter.cpp states the weights).

#include <cstddef>
#include <numbers>
#include <vector>

#include <mrf/mesh/surface_mesh.hpp>

namespace mrf::mesh {

struct ShapeDiameterOptions {
  /// N, rays per face (1 … 1024).
  int rays = 25;
  /// α, the opening angle of the cone of rays (0, π], radians.
  double cone_angle = 2 * std::numbers::pi / 3;
  /// Lengths farther than this many median absolute deviations from the
  /// median length are outliers (> 0).
  double outlier_mads = 1.5;
  /// Fill, smooth and normalise to [0, 1] (as CGAL::sdf_values_postprocessing);
  /// false: the raw mean lengths in the mesh's units, −1 for a face without
  /// a value.
  bool postprocess = true;
  /// The smoothing window is w = min(⌊√(#F/2000)⌋ + 1, max_window) edge
  /// steps (≥ 1). CGAL's rule alone grows without bound: 25 steps, some 3,000
  /// faces per face, at a million faces, where the smoothing would cost many
  /// times the rays; the cap first bites at 98,000 faces.
  int max_window = 7;
  /// Worker threads, 0 = all cores; the values do not depend on it.
  unsigned threads = 0;
};

struct ShapeDiameterResult {
  /// #F values, entry i for Face_index(i).
  std::vector<double> values;
  /// Faces with collinear corners: they cast no ray and are not hit.
  std::size_t degenerate_faces = 0;
  /// Non-degenerate faces none of whose rays counted.
  std::size_t faces_without_value = 0;
  /// Rays cast, and rays that counted (before outlier rejection).
  std::size_t rays_cast = 0, rays_counted = 0;
  /// Worker threads used.
  unsigned threads = 0;
};

/// The shape diameter function of every face of a triangle mesh.
/// \param mesh  a triangle mesh without removed elements, with at least one
///              non-degenerate face; closed and outward-oriented for the
///              values to mean thickness
/// \throws mrf::Error on a non-triangle face, a mesh without faces or
///         without any non-degenerate face, removed elements, or a bad option
ShapeDiameterResult shape_diameter(const SurfaceMesh& mesh, const ShapeDiameterOptions& options = {});

}  // namespace mrf::mesh
