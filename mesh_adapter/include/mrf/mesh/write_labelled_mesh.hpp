// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file write_labelled_mesh.hpp
/// Writing a mesh coloured by its vertex labels.

#include <cstdint>
#include <span>
#include <string>

#include <mrf/mesh/surface_mesh.hpp>

namespace mrf::mesh {

/// Writes mesh as PLY with per-vertex double x, y, z (so positions survive
/// exactly), uchar red, green, blue (label_colour of the label) and int label,
/// and the faces in mesh order as "list uchar int vertex_indices". Binary
/// little-endian by default, ASCII on request; the file is written atomically
/// (mrf::write_file_atomically) and is read back by read_mesh, with the labels
/// as attribute "ply:label".
///
/// \param path           output .ply file
/// \param mesh           mesh without removed elements, faces of at most 255 vertices
/// \param vertex_labels  #V labels, entry i for Vertex_index(i)
/// \param binary         binary_little_endian if true, ascii otherwise
/// \throws mrf::Error if #labels != #V, the mesh has garbage or a face is too
///         large, or naming path if it cannot be written
void write_labelled_ply(const std::string& path, const SurfaceMesh& mesh,
                       std::span<const std::uint8_t> vertex_labels, bool binary = true);

}  // namespace mrf::mesh
