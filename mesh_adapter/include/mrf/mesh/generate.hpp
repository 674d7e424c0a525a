// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file generate.hpp
/// Analytic test meshes with known curvature, for tests and benchmarks. All
/// are triangle meshes with faces oriented counter-clockwise seen from the
/// outside (outward normals).

#include "mrf/mesh/surface_mesh.hpp"

namespace mrf::mesh {

/// Icosahedron centred at the origin, each triangle split `subdivisions` times
/// into 4, vertices projected to the sphere of radius R: 10·4^s + 2 vertices,
/// 20·4^s faces. κmax = κmin = 1/R.
/// \throws mrf::Error unless 0 <= subdivisions <= 9 and R > 0
SurfaceMesh icosphere(int subdivisions, double R = 1.0);

/// Torus around the z axis, major radius R, tube radius r, nu segments around
/// z and nv around the tube; vertex (i, j) at angles u = 2πi/nu, θ = 2πj/nv:
///   ((R + r cos θ) cos u, (R + r cos θ) sin u, r sin θ),
/// each grid quad split along the diagonal (i, j)–(i+1, j+1). Curvatures
/// κ₁ = 1/r (across the tube), κ₂ = cos θ / (R + r cos θ).
/// \throws mrf::Error unless R > r > 0, nu >= 3, nv >= 3
SurfaceMesh torus(double R, double r, int nu, int nv);

/// Open cylinder (no caps) of radius R around the z axis, z ∈ [−height/2,
/// height/2], nu segments around and nv segments along the axis
/// (nu·(nv + 1) vertices), quads split along a diagonal. κmax = 1/R, κmin = 0.
/// \throws mrf::Error unless R > 0, height > 0, nu >= 3, nv >= 1
SurfaceMesh cylinder(double R, double height, int nu, int nv);

/// Dumbbell along the z axis: two spheres of radius R joined by a cylindrical
/// neck of radius r < R and length `neck`, revolved with nu segments around z.
/// The spheres' centres are at z = ±(neck/2 + √(R² − r²)); each sphere is cut
/// where its radius is r (the rings z = ±neck/2) and has nv segments from its
/// pole to that ring; the neck has the number of segments along z that makes
/// them about as long as the spheres' (at least 1). Those two rings are
/// concave creases, of turning angle atan(√(R² − r²) / r) in the smooth
/// surface; every other edge is convex or flat. Quads split along a diagonal,
/// a triangle fan at each pole: 2 + nu·(2nv − 1 + m) vertices, m the neck's
/// segments.
/// \throws mrf::Error unless R > r > 0, neck > 0, nu >= 3, nv >= 2
SurfaceMesh dumbbell(double R, double r, double neck, int nu, int nv);

/// The L-shaped prism [0, 2]×[0, 1]×[0, 1] ∪ [0, 1]×[0, 2]×[0, 1], its surface
/// a grid of squares of side 1/n each split into two triangles: 28n² faces,
/// 14n² + 2 vertices. The n edges on the line x = y = 1 (the inner corner of
/// the L) are concave right angles, the box edges convex right angles, all
/// other edges flat.
/// \throws mrf::Error unless 1 <= n <= 256
SurfaceMesh l_prism(int n);

/// Loop subdivision (CGAL::Subdivision_method_3) applied `levels` times to a
/// copy of a triangle mesh; each level multiplies the face count by 4.
/// \throws mrf::Error if levels < 0 or the mesh is not a pure triangle mesh
SurfaceMesh loop_subdivide(const SurfaceMesh& mesh, int levels);

}  // namespace mrf::mesh
