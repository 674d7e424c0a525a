// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file jet_curvature.hpp
/// Principal curvatures by osculating-jet fitting (Cazals & Pouget 2005),
/// CGAL::Monge_via_jet_fitting, as an independent cross-check of the
/// normal-cycle estimator.
///
/// At each vertex v the points N(v) (v and its neighbourhood, below) are
/// fitted in the least-squares sense by a bivariate polynomial (jet) of degree
/// d over the PCA plane of N(v), z = J_d(x, y); the Monge form at v then gives
/// the principal curvatures k₁ ≥ k₂ with respect to the Monge normal. The
/// Monge basis is made to comply with −n(v), n(v) the area-weighted mean of the
/// incident face normals (outward on an outward-oriented mesh), so that
///   κmax = k₁, κmin = k₂   (> 0 where convex, as the normal-cycle estimate),
/// dir_max / dir_min are the Monge directions d₁ / d₂ and `normal` is n(v).
///
/// Neighbourhood N(v): the `rings`-ring of v (all vertices within `rings` edge
/// hops), or, when radius p > 0, the vertices reached from v through edges
/// whose endpoints lie within r = p · L of v (L the largest bounding-box side).
/// If it holds fewer than (d+1)(d+2)/2 points it is grown ring by ring.

#include "mrf/mesh/curvature_result.hpp"
#include "mrf/mesh/surface_mesh.hpp"

namespace mrf::mesh {

struct JetCurvatureOptions {
  /// Ring neighbourhood size in edge hops, used when radius == 0.
  int rings = 2;
  /// p: if > 0, the neighbourhood is the connected set of vertices within r = p · L of v.
  double radius = 0.0;
  /// Degree d of the fitted jet, 2 to 4 (the Monge form is read to order 2).
  int degree = 2;
  /// Worker threads; 0 = all cores. The result does not depend on it.
  unsigned threads = 0;
};

/// Jet-fitting principal curvatures of the #V vertices of `mesh`. Vertices
/// with no incident face or too few reachable points get 0 (counted in warnings).
/// \throws mrf::Error if rings < 1, radius < 0 or not finite, degree not in
///         [2, 4], or the mesh has removed elements
CurvatureResult jet_curvature(const SurfaceMesh& mesh, const JetCurvatureOptions& options = {});

}  // namespace mrf::mesh
