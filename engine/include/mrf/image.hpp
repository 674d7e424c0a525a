// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file image.hpp
/// Grey-level images as MRF sites: PGM input/output and the 4-neighbour grid.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <mrf/site_graph.hpp>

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

/// The 4-neighbour grid: one site per pixel (index y * width + x), one 2-site
/// clique per horizontally or vertically adjacent pixel pair.
SiteGraph grid_site_graph(std::size_t width, std::size_t height);

}  // namespace mrf
