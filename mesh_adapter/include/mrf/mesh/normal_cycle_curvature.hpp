// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file normal_cycle_curvature.hpp
/// Normal-cycle curvature tensor (Cohen-Steiner & Morvan 2003).
///
/// At each vertex v the tensor is accumulated over a neighbourhood B of v,
///
///   T(v) = 1/|B| · Σ_{e ∈ E(B)} w(e) β(e) ê êᵀ ,
///
/// with ê the unit direction of edge e and β(e) its signed dihedral angle,
/// β = atan2((n₁ × n₂)·ê, n₁·n₂), n₁, n₂ the unit normals of the two faces of
/// e oriented so that the halfedge along ê has n₁'s face on its left. β > 0
/// where the edge is convex, β = 0 on border edges.
///
/// Ball mode (radius p > 0), r = p · L with L the largest bounding-box side:
/// B is the connected part of S ∩ Ball(v, r) containing v. It is gathered
/// face by face from the faces around v, crossing an edge into the next face
/// whenever that edge meets the ball. Every edge of the gathered faces is
/// clipped to the ball analytically, exactly once: w(e) = |e ∩ Ball|, also for
/// edges whose endpoints both lie outside. |B| = Σ_f |f ∩ Ball(v, r)|, the
/// exact area of the gathered faces inside the ball (polygons fan-triangulated).
///
/// 1-ring mode (p = 0): B is the union of the faces around v, |B| their total
/// area; w(e) = |e| for edges incident to v and |e|/2 for the other edges of
/// those faces (the link edges, on the border of B).
///
/// Eigen-decomposition (Eigen::SelfAdjointEigenSolver): the eigenvector most
/// parallel to the region normal n(v) = normalise(Σ_f |f ∩ B| n_f) is the
/// normal direction; the other eigenvalues, sorted, are κmax ≥ κmin. Their
/// eigenvectors are swapped: the eigenvector of κmax points along the minimum
/// curvature direction, so dir_max is the eigenvector of κmin and vice versa.
/// On a sphere of radius R with outward facets κmax = κmin → +1/R.

#include "mrf/mesh/curvature_result.hpp"
#include "mrf/mesh/surface_mesh.hpp"

namespace mrf::mesh {

struct NormalCycleOptions {
  /// p: radius of the ball as a fraction of the largest bounding-box side,
  /// r = p · L (the paper's "geodesic radius" in %, e.g. 0.01 or 0.05).
  /// 0 selects the 1-ring mode.
  double radius = 0.0;
  /// Worker threads; 0 = all cores. The result does not depend on it.
  unsigned threads = 0;
  /// A warning is issued when r < small_radius_edges × mean edge length.
  double small_radius_edges = 2.0;
};

/// Normal-cycle principal curvatures of the #V vertices of `mesh` (triangles
/// or polygons, borders and isolated vertices allowed; isolated vertices get 0).
/// \throws mrf::Error if radius < 0 or not finite, if the mesh has removed
///         elements, or if p > 0 on a mesh whose bounding box is a point.
CurvatureResult normal_cycle_curvature(const SurfaceMesh& mesh, const NormalCycleOptions& options = {});

}  // namespace mrf::mesh
