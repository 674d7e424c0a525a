// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal: what the picture functions of render.hpp share. rasteriser.cpp
// draws a Scene, colour_map.cpp holds the scalar colour map and its legend,
// write_png.cpp encodes pictures; render.cpp builds the scenes.

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include <mrf/mesh/render.hpp>
#include <mrf/mesh/surface_mesh.hpp>

namespace mrf::mesh::detail {

using Colour = std::array<std::uint8_t, 3>;

/// Largest picture width and height.
inline constexpr int max_side = 16384;

/// \throws mrf::Error "WHO: picture size WxH out of range (1..16384 each)"
void check_size(int width, int height, const std::string& who);

// What render draws. keys: one per vertex or face; equal keys, same region (no
// line between).
struct Scene {
  const SurfaceMesh* mesh = nullptr;
  std::span<const Colour> colours;
  bool per_face = false;
  // Vertex colours: pick the corner key of largest summed weight instead of
  // blending (labels). Ignored for face colours.
  bool crisp = false;
  std::span<const std::uint32_t> keys;  // same length as colours; empty: no lines
  // Lines between vertex pairs in their own colours, drawn over the surface.
  std::span<const std::array<std::uint32_t, 2>> edge_lines;
  std::span<const Colour> edge_colours;  // same length as edge_lines
  // Rows at the bottom of the picture kept free of the mesh (the legend).
  int bottom_band = 0;
};

/// Draws scene as render.hpp describes.
/// \throws mrf::Error as render_colored
Image render(const Scene& scene, const RenderOptions& options);

/// Moreland's cool-warm diverging map at t in [0, 1] (clamped): blue, white at 0.5, red.
Colour cool_warm(double t);

/// The ramp of render_confidence at c in [0, 1] (clamped): dark purple at 0,
/// red at 0.5, orange at 0.75, yellow at 0.9, pale grey at 1.
Colour confidence_ramp(double c);

/// Legend geometry: glyph scale and band height (0: the picture is too small).
struct Legend {
  int scale = 1, band = 0;
};

/// The legend of a width x height picture (render_scalar in render.hpp).
Legend legend_layout(int width, int height);

/// Draws the colour bar of `map` (over [0, 1]) from lo to hi and both numbers
/// in the band of l at the bottom of im.
void draw_legend(Image& im, const Legend& l, double lo, double hi, Colour (*map)(double) = cool_warm);

}  // namespace mrf::mesh::detail
