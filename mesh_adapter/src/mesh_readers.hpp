// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal: what the mesh format readers share. Each reader parses the bytes
// of one format into a Soup, which build_mesh turns into a halfedge mesh;
// read_mesh.cpp picks the reader by extension.

#include <array>
#include <charconv>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <mrf/memory_limit.hpp>
#include <mrf/mesh/read_mesh.hpp>

namespace mrf::mesh::detail {

/// What every reader produces before it becomes a halfedge mesh. The faces
/// are stored flat, without one allocation per face: face f has the vertex
/// indices corners[face_starts[f]] .. corners[face_starts[f + 1] - 1].
struct Soup {
  std::vector<std::array<double, 3>> points;
  std::vector<std::int64_t> corners;
  std::vector<std::size_t> face_starts{0};
  /// Per-vertex scalar properties (PLY only), each with #points values.
  std::vector<std::pair<std::string, std::vector<double>>> vertex_properties;
  /// Per-face scalar properties (PLY only), each with #faces values.
  std::vector<std::pair<std::string, std::vector<double>>> face_properties;
  /// Problems that did not stop reading.
  std::vector<std::string> warnings;

  std::size_t face_count() const { return face_starts.size() - 1; }
  /// Ends the face whose corners were appended since the last one.
  void end_face() { face_starts.push_back(corners.size()); }
  /// Room for `faces` more faces with `corners` corners in all.
  void reserve_faces(std::size_t faces, std::size_t corner_count) {
    face_starts.reserve(face_starts.size() + faces);
    corners.reserve(corners.size() + corner_count);
  }
};

/// The readers: path names the input in messages, bytes is its whole content.
/// \throws mrf::Error "PATH: ..." for input that does not parse
Soup read_off(const std::string& path, std::string_view bytes);
Soup read_ply(const std::string& path, std::string_view bytes);
Soup read_obj(const std::string& path, std::string_view bytes);
Soup read_stl(const std::string& path, std::string_view bytes);

/// The halfedge mesh of a soup, with its skipped faces and warnings (see read_mesh).
/// \throws mrf::Error "PATH: ..." for no vertices, too many, a non-finite
///         coordinate or a face index out of range
MeshInput build_mesh(const std::string& path, Soup soup);

/// std::isspace in the C locale, inline: ' ', '\t', '\n', '\v', '\f', '\r'.
inline bool is_space(char c) { return c == ' ' || (c >= '\t' && c <= '\r'); }

// Least memory one vertex and one face of a file cost while reading: the
// point in the soup plus its halfedge-mesh record, and a face's start and at
// least two corners.
inline constexpr std::uint64_t bytes_per_vertex = 2 * 3 * sizeof(double);
inline constexpr std::uint64_t bytes_per_face = sizeof(std::size_t) + 2 * sizeof(std::int64_t);

/// Refuses header counts that cannot fit in memory before anything is allocated.
inline void check_header_counts(const std::string& path, std::uint64_t vertices, std::uint64_t faces) {
  check_fits_in_memory(path + ": header declares " + std::to_string(vertices) + " vertices", vertices,
                       bytes_per_vertex);
  check_fits_in_memory(path + ": header declares " + std::to_string(faces) + " faces", faces, bytes_per_face);
}

// Tokenising for the text formats (OFF, PLY ASCII, OBJ, STL ASCII).

/// A whole token as a double ("+1" allowed); out-of-range magnitudes become
/// infinity, left for the finiteness check.
inline bool parse_double(std::string_view token, double& value) {
  if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);
  const auto [stop, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec == std::errc::result_out_of_range && stop == token.data() + token.size()) {
    value = std::numeric_limits<double>::infinity();  // caught by the finiteness check
    return true;
  }
  return ec == std::errc() && stop == token.data() + token.size();
}

/// The white-space separated words of line, in words (cleared first, so that
/// one vector serves every line without allocating).
inline void split_words(std::string_view line, std::vector<std::string_view>& words) {
  words.clear();
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i == line.size()) return;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    words.push_back(line.substr(start, i - start));
  }
}

}  // namespace mrf::mesh::detail
