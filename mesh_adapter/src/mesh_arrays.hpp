// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal: flat, cache-friendly copies of the connectivity and geometry of a
// SurfaceMesh that the per-vertex estimators read from many threads.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mrf/mesh/surface_mesh.hpp"

namespace mrf::mesh::detail {

// One corner of a face: its vertex, the edge to the next corner and the face
// across that edge (-1 on a border). 12 bytes, one array for all faces.
struct Corner {
  std::uint32_t vertex;
  std::uint32_t edge;
  std::int32_t opposite_face;
};

// Per-edge data read together by the estimators: one 64-byte cache line.
struct alignas(64) EdgeRecord {
  std::uint32_t vertex[2];
  double length;
  double tensor[6];  // β ê êᵀ: xx xy xz yy yz zz
};

// All indices below are internal: vertices are renumbered in breadth-first
// order over the mesh, faces and edges by their smallest internal vertex, so
// that neighbourhood queries touch nearby memory. original_vertex maps back.
struct MeshArrays {
  std::size_t nv = 0, nf = 0, ne = 0;
  std::vector<std::uint32_t> original_vertex;       // internal -> Vertex_index
  std::vector<std::uint32_t> internal_vertex;       // Vertex_index -> internal
  std::vector<Eigen::Vector3d> pos;                 // nv
  std::vector<std::uint32_t> face_begin;            // nf + 1, into corners
  std::vector<Corner> corners;
  std::vector<double> face_area;                    // fan-triangulated area
  std::vector<Eigen::Vector3d> face_normal;         // unit Newell normal, 0 if degenerate
  std::vector<EdgeRecord> edges;                    // ne
  std::vector<std::uint32_t> vf_begin, vf_face;     // vertex -> incident faces
  std::vector<std::uint32_t> vv_begin, vv_vertex;   // vertex -> neighbour vertices
  double bbox_max_side = 0.0;
  double mean_edge_length = 0.0;
};

/// Throws mrf::Error (prefixed by `who`) if the mesh has removed elements.
void check_mesh(const SurfaceMesh& mesh, const char* who);

/// Builds the arrays; the edge dihedral data only when `edge_geometry`.
MeshArrays build_mesh_arrays(const SurfaceMesh& mesh, bool edge_geometry = true);

/// Area-weighted mean of the incident face normals, normalised (0 if none).
Eigen::Vector3d vertex_normal(const MeshArrays& m, std::uint32_t v);

}  // namespace mrf::mesh::detail
