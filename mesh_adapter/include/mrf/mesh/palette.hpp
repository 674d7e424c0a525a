// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file palette.hpp
/// Colours for label visualisation.

#include <array>
#include <cstdint>

namespace mrf::mesh {

/// Number of distinct colours label_colour gives before it repeats.
inline constexpr unsigned label_colour_count = 24;

/// RGB colour of a label, repeating after label_colour_count labels.
///
/// Design: labels 0-7 are the Okabe-Ito palette in its usual order (orange,
/// sky blue, bluish green, yellow, blue, vermillion, reddish purple, grey), so
/// that few labels look as they always did. Labels 8-23 come from Paul Tol's
/// colour-blind-safe qualitative sets (bright, vibrant, muted, light; their
/// greys left out, as they look like the unlabelled surface), in greedy order:
/// each next colour is the candidate whose smallest CIELAB distance to the
/// colours before it is largest, the distance taken as the minimum over normal,
/// protanopic and deuteranopic vision (Machado et al. 2009 simulation, full
/// severity). So the first labels are the most distinct for every viewer, and
/// the smallest such distance falls slowly as labels are added (29 for label
/// 8, about 7 for label 23). No two of the 24 are equal.
/// \param label  any label value
/// \returns {red, green, blue}, each 0..255
inline std::array<std::uint8_t, 3> label_colour(unsigned label) {
  static constexpr std::array<std::array<std::uint8_t, 3>, label_colour_count> palette{{
      {0xE6, 0x9F, 0x00}, {0x56, 0xB4, 0xE9}, {0x00, 0x9E, 0x73}, {0xF0, 0xE4, 0x42},  // Okabe-Ito
      {0x00, 0x72, 0xB2}, {0xD5, 0x5E, 0x00}, {0xCC, 0x79, 0xA7}, {0x99, 0x99, 0x99},
      {0xEE, 0xDD, 0x88}, {0x33, 0x22, 0x88}, {0x88, 0x22, 0x55}, {0x99, 0xDD, 0xFF},  // Tol, greedy order
      {0x11, 0x77, 0x33}, {0x99, 0x99, 0x33}, {0xFF, 0xAA, 0xBB}, {0xAA, 0x33, 0x77},
      {0xEE, 0x66, 0x77}, {0xEE, 0x88, 0x66}, {0xBB, 0xCC, 0x33}, {0xCC, 0x33, 0x11},
      {0x22, 0x88, 0x33}, {0x44, 0x77, 0xAA}, {0xAA, 0x44, 0x99}, {0xEE, 0x77, 0x33}}};
  return palette[label % label_colour_count];
}

}  // namespace mrf::mesh
