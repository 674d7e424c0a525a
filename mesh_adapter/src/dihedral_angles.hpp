// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Face normals, signed dihedral angles and edge lengths of a surface mesh,
// shared by the "dihedral" edge attribute, the dihedral clique weights and
// segment's boundary weights, so that all three read the same angle.

#include <vector>

#include <mrf/mesh/surface_mesh.hpp>

namespace mrf::mesh::detail {

// Newell's vector of a face: its direction is the polygon's normal, its length
// twice its area (both exact for a planar polygon).
Vector newell(const SurfaceMesh& mesh, SurfaceMesh::Face_index f);

// v / |v|, or the zero vector for v = 0.
Vector unit(const Vector& v);

// The signed dihedral angle of every edge, #E entries in Edge_index order: the
// turning angle between the unit Newell normals of its two faces about the
// edge, > 0 convex, < 0 concave (outward-oriented faces); 0 on a border edge
// and where both the sine and the cosine vanish (a degenerate face).
std::vector<double> signed_dihedral_angles(const SurfaceMesh& mesh);

// The length of every edge, #E entries in Edge_index order.
std::vector<double> edge_lengths(const SurfaceMesh& mesh);

}  // namespace mrf::mesh::detail
