// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file write_labelled_elements.hpp
/// Writing a mesh coloured by the labels of its vertices, edges or faces.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <mrf/enum_names.hpp>
#include <mrf/mesh/element_sites.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/surface_mesh.hpp>

namespace mrf::mesh {

/// Vertex labels drawn from edge labels: each vertex takes the label carried
/// by most of its incident edges (ties: the smallest such label; a vertex
/// without edges: label 0).
/// \param mesh         mesh without removed elements
/// \param edge_labels  #E labels in edge-site order (ordered_edges)
/// \returns #V labels, entry i for Vertex_index(i)
/// \throws mrf::Error if #labels != #E or the mesh has garbage
std::vector<std::uint8_t> vertex_labels_from_edges(const SurfaceMesh& mesh,
                                                   std::span<const std::uint8_t> edge_labels);

/// The file formats of a labelled mesh.
enum class MeshFormat { ply, off, obj };

/// The names of the formats, which are also their extensions (without the dot).
inline constexpr std::array<EnumName<MeshFormat>, 3> mesh_format_names{{
    {MeshFormat::ply, "ply", ""},
    {MeshFormat::off, "off", ""},
    {MeshFormat::obj, "obj", ""},
}};

/// The name of format in mesh_format_names: "ply", "off" or "obj".
constexpr std::string_view to_string(MeshFormat format) { return enum_name(mesh_format_names, format); }

/// Parses a name of mesh_format_names (exact, lower case).
/// \throws mrf::Error "mesh format 'NAME': unknown (known: ply, off, obj)"
MeshFormat parse_mesh_format(std::string_view name);

/// The format named by the extension of path (.ply, .off, .obj, any case; as
/// mrf::lowercase_extension finds it), or none for any other extension or
/// none at all.
std::optional<MeshFormat> mesh_format_of(std::string_view path);

/// Grey of a face or edge that carries no site (skipped on reading): not a
/// colour of label_colour's palette order, so it reads as "no label".
inline constexpr std::array<std::uint8_t, 3> unlabelled_colour{0x80, 0x80, 0x80};

/// Writes the mesh of input coloured by the labels of one kind of site, with
/// every vertex and every face of the input file in file order (faces that the
/// reader skipped included), atomically (mrf::write_file_atomically). Colours
/// are label_colour (palette.hpp); an element without a site (input_sites:
/// a skipped face, an edge of skipped faces only) gets unlabelled_colour and,
/// where the format has a label, label -1. read_mesh reads every format back
/// with the same vertices and faces (and skips the same faces again).
///
/// PLY (binary little-endian, or ASCII if !binary): elements vertex, face,
/// then edge; vertices double x, y, z (positions survive exactly), faces
/// "list uchar int vertex_indices".
/// - vertex: per-vertex uchar red, green, blue and int label (read back as
///   attribute "ply:label");
/// - face: per-face uchar red, green, blue and int label after the index list
///   (read back as face attribute "ply:label");
/// - edge: each vertex gets vertex_labels_from_edges (majority of its incident
///   edges) as uchar red, green, blue and int label; the exact labels follow as
///   an "edge" element of int vertex1, int vertex2 (the smaller index first),
///   uchar red, green, blue and int label, one per input edge in input edge
///   order (read_mesh skips that element).
/// - with `quality` (one value per site, such as the confidence of the
///   labels): a "float quality" after each element's label, the property
///   MeshLab shows as colours; 0 for an element without a site. Edge sites:
///   on the edge element, and each vertex has the mean over its edges (read
///   back as attribute "ply:quality", per face for face sites).
///
/// OFF (ASCII): vertex and edge sites as COFF, each vertex "x y z r g b 255"
/// (RGBA, 0..255; edge sites: the majority colour as for PLY); face sites as
/// OFF with each face's colour "r g b" (0..255) after its indices. No label
/// numbers, no edges.
///
/// OBJ (ASCII): vertex and edge sites as "v x y z r g b" (colours 0..1, the
/// common extension); face sites as plain "v x y z" and the faces in file
/// order in runs of equal label, each run opened by "g label_N" and
/// "usemtl label_N" ("skipped" for faces without a site; no material library
/// is written). Faces are "f" with 1-based indices.
///
/// Positions are written in the shortest form that reads back to the same
/// double in every format.
///
/// \param path    output file
/// \param input   mesh as read_mesh returns it (faces of at most 255 vertices for PLY)
/// \param kind    which elements the labels belong to
/// \param labels  site_count(input.mesh, kind) labels in site order
/// \param format  file format (the extension of path is not looked at)
/// \param binary  PLY only: binary_little_endian if true, ascii otherwise
/// \param quality PLY only: empty, or site_count(mesh, kind) values written as "quality"
///                (OFF and OBJ have no such property and ignore it)
/// \param threads threads building the PLY and OFF text in fixed chunks of
///                elements (0 = all cores); the file does not depend on it
/// \throws mrf::Error if the label count is not site_count(mesh, kind) (naming
///         both counts and the kind), or the quality count is neither 0 nor
///         that, the mesh has garbage or a face is too large, or naming path
///         if it cannot be written
void write_labelled_mesh(const std::string& path, const MeshInput& input, SiteKind kind,
                        std::span<const std::uint8_t> labels, MeshFormat format = MeshFormat::ply,
                        bool binary = true, std::span<const double> quality = {}, int threads = 1);

/// As above for a mesh without skipped faces, as PLY.
void write_labelled_mesh(const std::string& path, const SurfaceMesh& mesh, SiteKind kind,
                        std::span<const std::uint8_t> labels, bool binary = true);

}  // namespace mrf::mesh
