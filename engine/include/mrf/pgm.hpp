// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file pgm.hpp
/// Grey-level images: PGM input and output (grid_graph.hpp makes their sites).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mrf {

/// width × height grey values in row-major order (pixel (x, y) is
/// pixels[y * width + x]), each in [0, maxval].
struct GreyImage {
  std::size_t width = 0, height = 0;
  std::uint16_t maxval = 255;
  std::vector<std::uint16_t> pixels;
};

/// Reads a binary (P5) or ASCII (P2) PGM, '#' comments allowed in the header,
/// maxval 1…65535 (two bytes per sample, big-endian, above 255).
/// \throws mrf::Error naming the file: not a PGM, bad header, size over
///         2^28 pixels, truncated data, a sample above maxval
GreyImage read_pgm(const std::string& path);

/// Parses a PGM already in memory exactly as read_pgm parses a file with that
/// content; messages name `name` instead of a path.
GreyImage read_pgm_data(std::string_view data, const std::string& name);

/// Writes a binary PGM, as write_file_atomically writes (a regular file
/// atomically, a pipe or device in place, "-" to standard output).
void write_pgm(const std::string& path, const GreyImage& image);

}  // namespace mrf
