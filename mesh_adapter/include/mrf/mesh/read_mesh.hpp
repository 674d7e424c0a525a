// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file read_mesh.hpp
/// Reading a surface mesh from OFF, PLY, OBJ or STL, keeping the file's vertex order.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <mrf/mesh/surface_mesh.hpp>

namespace mrf::mesh {

/// A face of the file that the halfedge mesh does not hold (fewer than 3
/// distinct vertices, or one that would make it non-manifold or
/// inconsistently oriented).
struct SkippedFace {
  /// Its position among the file's faces, 0-based.
  std::size_t index = 0;
  /// Its vertex indices as the file lists them (each < #V).
  std::vector<std::uint32_t> vertices;
};

/// A mesh as read from a file.
struct MeshInput {
  /// Vertex i of the file is Vertex_index(i); faces are in file order, minus skipped ones.
  SurfaceMesh mesh;
  /// The file's faces that mesh does not hold, in file order (increasing
  /// index). Face j of the file is thus either skipped_faces[s] or
  /// Face_index(j - s), s being the number of skipped faces before j; the file
  /// has mesh.number_of_faces() + skipped_faces.size() faces.
  std::vector<SkippedFace> skipped_faces;
  /// Problems that did not stop reading, one line each (skipped faces...).
  std::vector<std::string> warnings;
  /// The path the mesh was read from.
  std::string path;
};

/// Prefix of the vertex property maps holding per-vertex PLY properties: the
/// PLY property "quality" becomes the double map "v:ply:quality". The extra
/// "ply:" keeps file names from clashing with CGAL's own maps ("v:point"...).
inline constexpr std::string_view ply_property_prefix = "v:ply:";

/// Prefix of the face property maps holding per-face PLY properties: the PLY
/// face property "label" becomes the double map "f:ply:label".
inline constexpr std::string_view ply_face_property_prefix = "f:ply:";

/// Reads a mesh; the format is chosen by the extension, case-insensitively.
///
/// - .off: OFF with its variants (the ST, C, N, 4 and n keyword prefixes:
///   COFF, NOFF, homogeneous 4OFF..., ASCII or "OFF BINARY"); an ASCII vertex
///   or face is one line, numbers after the coordinates or indices (normals,
///   colours, texture coordinates) are ignored;
/// - .ply: ASCII, binary little- and big-endian; every scalar vertex property
///   other than x, y, z (of any PLY number type) is kept as a double property
///   map named ply_property_prefix + NAME, and every scalar face property
///   as a double face map named ply_face_property_prefix + NAME (values of
///   skipped faces dropped, so entry i belongs to Face_index(i)); list
///   properties other than vertex_indices and other elements are skipped; ASCII
///   values keep their decimal precision even where the type is float;
/// - .obj: "v" and "f" records ("f 1/2/3 ..." and negative indices allowed);
/// - .stl: ASCII or binary; STL has no shared vertices, so
///   equal points are merged, numbered in order of first appearance.
///
/// Every vertex of the file is kept, isolated ones included. Faces are kept as
/// polygons; a face that the halfedge mesh cannot hold (fewer than 3 distinct
/// vertices, or one that would make the mesh non-manifold or inconsistently
/// oriented) is skipped (kept in MeshInput::skipped_faces with its file index),
/// and each kind of skip gives one warning with its count and first face
/// (0-based, in file order).
///
/// \param path  mesh file
/// \throws mrf::Error "FILE: ..." for a missing file, an unknown extension, a
///         file that does not parse ("FILE: not a valid OFF file (...)"), no
///         vertices, a face index out of range (naming the face) or a
///         non-finite coordinate (naming the vertex), and before allocating,
///         for header counts (OFF, PLY) that cannot fit in memory
///         ("FILE: header declares N vertices, at least … ; more than the … of
///         memory", see mrf/memory_limit.hpp) or in the rest of the file (PLY)
MeshInput read_mesh(const std::string& path);

/// Reads a mesh from the bytes of a file already in memory, exactly as
/// read_mesh reads a file with that content (used by the fuzz targets and by
/// tests that embed their input).
/// \param data    the file's bytes
/// \param format  the file's extension, with or without the dot, any case
///                ("off", ".PLY")
/// \param name    what messages and MeshInput::path call the input
/// \throws mrf::Error as read_mesh, naming `name`
MeshInput read_mesh_data(std::string_view data, std::string_view format, const std::string& name);

/// The mesh of vertex and face arrays, built exactly as read_mesh builds the
/// mesh of a file listing these vertices and faces in this order (same
/// skipped faces, warnings and messages, naming `name`). The arrays are read
/// in place.
/// \param points   #V by 3 vertex positions, row by row (3·#V values)
/// \param faces    #F by `corners` 0-based vertex indices, row by row
/// \param corners  vertices per face, at least 3
/// \throws mrf::Error "NAME: ..." for no vertices, a non-finite coordinate or
///         a face index out of range (naming the vertex or face), or array
///         lengths that are not multiples of 3 and `corners`
MeshInput mesh_from_arrays(std::span<const double> points, std::span<const std::int64_t> faces, std::size_t corners,
                           const std::string& name);
/// As above, with 32-bit indices.
MeshInput mesh_from_arrays(std::span<const double> points, std::span<const std::int32_t> faces, std::size_t corners,
                           const std::string& name);

/// Names (without prefix) of the per-vertex PLY properties kept by read_mesh,
/// sorted; empty for meshes not read from PLY.
/// \param mesh  mesh returned by read_mesh
std::vector<std::string> ply_vertex_property_names(const SurfaceMesh& mesh);

/// Names (without prefix) of the per-face PLY properties kept by read_mesh,
/// sorted; empty for meshes not read from PLY.
/// \param mesh  mesh returned by read_mesh
std::vector<std::string> ply_face_property_names(const SurfaceMesh& mesh);

}  // namespace mrf::mesh
