// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file dihedral_mean_curvature.hpp
/// Discrete mean curvature from the dihedral angles of a vertex's 1-ring.

#include <Eigen/Core>

#include <mrf/mesh/surface_mesh.hpp>

namespace mrf::mesh {

/// Per-vertex mean curvature H(v) = sum over edges e of v of beta(e) |e|, divided
/// by 4 A(v). beta(e) is the signed angle between the normals of the two faces
/// of e, positive where the surface is convex with respect to the face
/// orientation (so a sphere with outward faces has H = +1/R, and reversing the
/// orientation flips the sign); border edges contribute 0. A(v) is v's share of
/// the area of its faces, A(f)/k for a face with k vertices (one third for a
/// triangle), so the shares sum to the mesh area. Polygon normals and areas
/// are the Newell vector area, exact for planar polygons. An isolated vertex,
/// or one with zero area, gets H = 0. Like any 1-ring estimate it is accurate
/// on regular meshes only: on a subdivided icosahedron it is within 1-2% of 1/R
/// at valence-6 vertices but 15% high at the valence-5 ones.
///
/// \param mesh  mesh without removed elements
/// \returns #V vector, entry i for Vertex_index(i)
/// \throws mrf::Error if the mesh has garbage
Eigen::VectorXd dihedral_mean_curvature(const SurfaceMesh& mesh);

}  // namespace mrf::mesh
