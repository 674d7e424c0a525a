// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal: what the mesh format readers share. Each reader parses the bytes
// of one format into a Soup, which build_mesh turns into a halfedge mesh;
// read_mesh.cpp picks the reader by extension.

#include <array>
#include <cctype>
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

/// What every reader produces before it becomes a halfedge mesh.
struct Soup {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<std::int64_t>> faces;
  /// Per-vertex scalar properties (PLY only), each with #points values.
  std::vector<std::pair<std::string, std::vector<double>>> vertex_properties;
  /// Per-face scalar properties (PLY only), each with #faces values.
  std::vector<std::pair<std::string, std::vector<double>>> face_properties;
  /// Problems that did not stop reading.
  std::vector<std::string> warnings;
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

inline bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

// Least memory one vertex and one face of a file cost while reading: the
// point (or index list) in the soup plus its halfedge-mesh record.
inline constexpr std::uint64_t bytes_per_vertex = 2 * 3 * sizeof(double);
inline constexpr std::uint64_t bytes_per_face = sizeof(std::vector<std::int64_t>);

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

/// The white-space separated words of line.
inline std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i == line.size()) return words;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    words.push_back(line.substr(start, i - start));
  }
}

}  // namespace mrf::mesh::detail
