// SPDX-License-Identifier: GPL-3.0-or-later
// The colour map of render_scalar and its legend: a colour bar with the end
// values in a built-in bitmap font.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>

#include "render_internal.hpp"

namespace mrf::mesh::detail {

// Moreland's cool-warm diverging map, sampled at 9 points.
Colour cool_warm(double t) {
  static constexpr std::array<std::array<double, 3>, 9> table{{{59, 76, 192},
                                                              {98, 130, 234},
                                                              {141, 176, 254},
                                                              {184, 208, 249},
                                                              {221, 221, 221},
                                                              {245, 196, 173},
                                                              {244, 154, 123},
                                                              {222, 96, 77},
                                                              {180, 4, 38}}};
  t = std::clamp(t, 0.0, 1.0) * double(table.size() - 1);
  const std::size_t i = std::min(std::size_t(t), table.size() - 2);
  const double u = t - double(i);
  Colour c;
  for (int k = 0; k < 3; ++k) c[k] = std::uint8_t(std::lround((1 - u) * table[i][k] + u * table[i + 1][k]));
  return c;
}

// Stops chosen so that the range where labellings differ, 0.5 to 1, spans
// red, orange and yellow, and near-certain sites fade into a neutral grey.
Colour confidence_ramp(double c) {
  static constexpr std::array<std::pair<double, std::array<double, 3>>, 5> stops{{{0.0, {70, 0, 90}},
                                                                                  {0.5, {200, 25, 30}},
                                                                                  {0.75, {240, 140, 40}},
                                                                                  {0.9, {245, 220, 90}},
                                                                                  {1.0, {235, 235, 228}}}};
  c = std::clamp(c, 0.0, 1.0);
  std::size_t i = 0;
  while (i + 2 < stops.size() && c > stops[i + 1].first) ++i;
  const double u = (c - stops[i].first) / (stops[i + 1].first - stops[i].first);
  Colour out;
  for (int k = 0; k < 3; ++k)
    out[k] = std::uint8_t(std::lround((1 - u) * stops[i].second[k] + u * stops[i + 1].second[k]));
  return out;
}

namespace {

// A 5x7 bitmap font for the characters of printf's %g: each glyph is 7 rows
// of 5 bits, the most significant of the 5 on the left.
const std::array<std::uint8_t, 7>* glyph(char ch) {
  static constexpr std::array<std::uint8_t, 7> digits[10] = {
      {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}, {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E},
      {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}, {0x1E, 0x01, 0x01, 0x0E, 0x01, 0x01, 0x1E},
      {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}, {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E},
      {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}, {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08},
      {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}, {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}};
  static constexpr std::array<std::uint8_t, 7> minus{0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00};
  static constexpr std::array<std::uint8_t, 7> plus{0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00};
  static constexpr std::array<std::uint8_t, 7> point{0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C};
  static constexpr std::array<std::uint8_t, 7> e{0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E};
  if (ch >= '0' && ch <= '9') return &digits[ch - '0'];
  if (ch == '-') return &minus;
  if (ch == '+') return &plus;
  if (ch == '.') return &point;
  if (ch == 'e') return &e;
  return nullptr;  // drawn as a space
}

void fill(Image& im, int x0, int y0, int w, int h, const Colour& c) {
  for (int y = std::max(0, y0); y < std::min(im.height, y0 + h); ++y)
    for (int x = std::max(0, x0); x < std::min(im.width, x0 + w); ++x)
      std::memcpy(&im.rgb[3 * (std::size_t(y) * std::size_t(im.width) + std::size_t(x))], c.data(), 3);
}

// Text width in pixels at scale s: 6 s per character less the last gap.
int text_width(const std::string& text, int s) { return text.empty() ? 0 : int(text.size()) * 6 * s - s; }

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

void draw_text(Image& im, int x0, int y0, const std::string& text, int s) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto* g = glyph(text[i]);
    if (!g) continue;
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col)
        if ((*g)[row] >> (4 - col) & 1) fill(im, x0 + int(i) * 6 * s + col * s, y0 + row * s, s, s, {0, 0, 0});
  }
}

}  // namespace

Legend legend_layout(int width, int height) {
  if (width < 60 || height < 40) return {};
  Legend l;
  l.scale = 1 + std::min(width, height) / 400;
  l.band = 24 * l.scale;  // 4 margin, 8 bar, 3 gap, 7 text, 2 margin
  return l;
}

// The colour bar from lo to hi and both numbers, in the band at the bottom.
void draw_legend(Image& im, const Legend& l, double lo, double hi, Colour (*map)(double)) {
  const int s = l.scale, top = im.height - l.band;
  const int margin = std::max(2 * s, im.width / 20);
  const int x0 = margin, x1 = im.width - margin;  // bar columns [x0, x1)
  for (int x = x0; x < x1; ++x)
    fill(im, x, top + 4 * s, 1, 8 * s, map(x1 - x0 > 1 ? double(x - x0) / double(x1 - x0 - 1) : 0.5));
  const std::string a = number(lo), b = number(hi);
  const int ty = top + 15 * s;
  draw_text(im, x0, ty, a, s);
  draw_text(im, std::max(x0 + text_width(a, s) + 3 * s, x1 - text_width(b, s)), ty, b, s);
}

}  // namespace mrf::mesh::detail
