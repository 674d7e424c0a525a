// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of mrf/mesh/render.hpp: the software rasteriser (labels, scalar
// field, lines, depth test, views, errors) and PNG output.

#include <mrf/mesh/render.hpp>

#include <png.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include <mrf/mesh/element_sites.hpp>
#include <mrf/mesh/generate.hpp>
#include <mrf/mesh/palette.hpp>

#include "temp_dir.hpp"

using namespace mrf::mesh;

namespace {

using Rgb = std::array<int, 3>;

Rgb pixel(const Image& im, int x, int y) {
  const std::size_t i = 3 * (std::size_t(y) * std::size_t(im.width) + std::size_t(x));
  return {im.rgb[i], im.rgb[i + 1], im.rgb[i + 2]};
}

bool is_black(const Rgb& p) { return p[0] < 16 && p[1] < 16 && p[2] < 16; }

// The label whose palette colour is closest in direction to p (shading scales
// a colour, it does not change its direction).
int closest_label(const Rgb& p, int labels) {
  int best = -1;
  double best_cos = -1.0;
  for (int l = 0; l < labels; ++l) {
    const auto c = label_colour(unsigned(l));
    double dot = 0, pp = 0, cc = 0;
    for (int k = 0; k < 3; ++k) dot += p[k] * double(c[k]), pp += double(p[k]) * p[k], cc += double(c[k]) * c[k];
    const double cos = pp > 0 ? dot / std::sqrt(pp * cc) : -1.0;
    if (cos > best_cos) best_cos = cos, best = l;
  }
  return best;
}

// The views of the tests below are z up (the label splits are by z).
RenderOptions options(int w, int h, RenderOptions::View view = RenderOptions::View::front) {
  RenderOptions o;
  o.width = w, o.height = h, o.view = view;
  o.up = RenderOptions::Up::z;
  return o;
}

// Default options but the size.
RenderOptions sized(int w, int h) {
  RenderOptions o;
  o.width = w, o.height = h;
  return o;
}

// Axis-aligned box [0, sx] x [0, sy] x [0, sz], 12 outward triangles.
SurfaceMesh box(double sx, double sy, double sz) {
  SurfaceMesh m;
  std::array<SurfaceMesh::Vertex_index, 8> v;
  for (int i = 0; i < 8; ++i) v[i] = m.add_vertex(Point(i & 1 ? sx : 0, i & 2 ? sy : 0, i & 4 ? sz : 0));
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.add_face(v[q[0]], v[q[1]], v[q[2]]);
    m.add_face(v[q[0]], v[q[2]], v[q[3]]);
  }
  return m;
}

bool is_background(const Rgb& p) { return p == Rgb{255, 255, 255}; }

// Pixels the mesh covers (not the white background), as a fraction.
double covered_fraction(const Image& im) {
  std::size_t n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) n += !is_background(pixel(im, x, y));
  return double(n) / (double(im.width) * im.height);
}

// Bounding box of the covered pixels: {x0, y0, x1, y1}, inclusive.
std::array<int, 4> covered_box(const Image& im) {
  std::array<int, 4> b{im.width, im.height, -1, -1};
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (!is_background(pixel(im, x, y)))
        b = {std::min(b[0], x), std::min(b[1], y), std::max(b[2], x), std::max(b[3], y)};
  return b;
}

// Vertex label 1 above the plane z = 0 (up in every view but top), 0 below.
std::vector<std::uint8_t> split_by_z(const SurfaceMesh& m) {
  std::vector<std::uint8_t> labels;
  for (const auto v : m.vertices()) labels.push_back(m.point(v).z() > 0 ? 1 : 0);
  return labels;
}

struct Decoded {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

Decoded read_png(const std::string& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  Decoded d;
  if (!png_image_begin_read_from_file(&img, path.c_str())) {
    ADD_FAILURE() << path << ": " << img.message;
    return d;
  }
  img.format = PNG_FORMAT_RGB;
  d.width = int(img.width), d.height = int(img.height);
  d.rgb.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, d.rgb.data(), 0, nullptr)) ADD_FAILURE() << path << ": " << img.message;
  return d;
}

}  // namespace

TEST(Render, VertexLabelsSplitByHeightFrontView) {
  const SurfaceMesh m = icosphere(3);
  const std::vector<std::uint8_t> labels = split_by_z(m);
  const Image im = render_labels(m, SiteKind::vertex, labels, options(200, 160));
  ASSERT_EQ(im.width, 200);
  ASSERT_EQ(im.height, 160);
  ASSERT_EQ(im.rgb.size(), 200u * 160u * 3u);
  // The sphere fills the height less a 5% margin: radius 72 px around (100, 80).
  const int cx = 100, cy = 80;
  for (int y = cy - 60; y <= cy - 6; ++y) EXPECT_EQ(closest_label(pixel(im, cx, y), 2), 1) << "row " << y;
  for (int y = cy + 6; y <= cy + 60; ++y) EXPECT_EQ(closest_label(pixel(im, cx, y), 2), 0) << "row " << y;
  // A black line where the labels change, near the middle row.
  int black = 0;
  for (int y = cy - 8; y <= cy + 8; ++y)
    for (int x = cx - 40; x <= cx + 40; ++x) black += is_black(pixel(im, x, y));
  EXPECT_GT(black, 40);
  // Corners are background.
  for (const auto& [x, y] : {std::pair{0, 0}, {199, 0}, {0, 159}, {199, 159}})
    EXPECT_EQ(pixel(im, x, y), (Rgb{255, 255, 255}));
  // The centre is lit by the headlight; the rim is darker.
  const Rgb centre = pixel(im, cx, cy - 10), rim = pixel(im, cx, cy - 66);
  EXPECT_GT(centre[0] + centre[1] + centre[2], rim[0] + rim[1] + rim[2]);
}

TEST(Render, NoLinesWithoutLabelEdgesAndCustomBackground) {
  const SurfaceMesh m = icosphere(3);
  RenderOptions o = options(200, 160);
  o.label_edges = false;
  o.background = {10, 200, 30};
  const Image im = render_labels(m, SiteKind::vertex, split_by_z(m), o);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) ASSERT_FALSE(is_black(pixel(im, x, y))) << x << " " << y;
  EXPECT_EQ(pixel(im, 0, 0), (Rgb{10, 200, 30}));
  EXPECT_EQ(pixel(im, 199, 159), (Rgb{10, 200, 30}));
}

TEST(Render, DepthTestHidesTheBackHalf) {
  // Label 1 on the front half (y < 0), 0 behind: seen from the front, only 1.
  const SurfaceMesh m = icosphere(3);
  std::vector<std::uint8_t> labels;
  for (const auto v : m.vertices()) labels.push_back(m.point(v).y() < 0 ? 1 : 0);
  RenderOptions o = options(160, 160);
  o.label_edges = false;
  const Image im = render_labels(m, SiteKind::vertex, labels, o);
  int covered = 0;
  for (int y = 20; y < 140; ++y)
    for (int x = 20; x < 140; ++x) {
      const double r = std::hypot(x + 0.5 - 80, y + 0.5 - 80);
      if (r > 60) continue;
      ++covered;
      ASSERT_EQ(closest_label(pixel(im, x, y), 2), 1) << x << " " << y;
    }
  EXPECT_GT(covered, 10000);
  // Seen from the top (y up in the picture), the front (y < 0) is at the bottom.
  const Image top = render_labels(m, SiteKind::vertex, labels, options(160, 160, RenderOptions::View::top));
  EXPECT_EQ(closest_label(pixel(top, 80, 80 + 40), 2), 1);
  EXPECT_EQ(closest_label(pixel(top, 80, 80 - 40), 2), 0);
}

TEST(Render, FaceAndEdgeLabels) {
  const SurfaceMesh m = icosphere(2);
  std::vector<std::uint8_t> faces;
  for (const auto f : m.faces()) {
    double z = 0;
    for (const auto v : m.vertices_around_face(m.halfedge(f))) z += m.point(v).z();
    faces.push_back(z > 0 ? 2 : 4);
  }
  for (const double crease : {30.0, 0.0, 180.0}) {
    RenderOptions o = options(200, 160);
    o.crease_degrees = crease;
    const Image im = render_labels(m, SiteKind::face, faces, o);
    EXPECT_EQ(closest_label(pixel(im, 100, 30), 8), 2);
    EXPECT_EQ(closest_label(pixel(im, 100, 130), 8), 4);
    int black = 0;
    for (int y = 70; y <= 90; ++y) black += is_black(pixel(im, 100, y));
    EXPECT_GT(black, 0);
  }
  // Flat and smooth shading differ.
  RenderOptions flat = options(200, 160), smooth = options(200, 160);
  flat.crease_degrees = 0;
  smooth.crease_degrees = 180;
  EXPECT_NE(render_labels(m, SiteKind::face, faces, flat).rgb, render_labels(m, SiteKind::face, faces, smooth).rgb);
  // Edge labels: lines in their colours.
  const auto pairs = edge_vertex_pairs(m);
  std::vector<std::uint8_t> edges;
  for (const auto& [a, b] : pairs)
    edges.push_back(m.point(SurfaceMesh::Vertex_index(a)).z() + m.point(SurfaceMesh::Vertex_index(b)).z() > 0 ? 1 : 0);
  const Image im = render_labels(m, SiteKind::edge, edges, options(200, 160));
  // Coloured (not grey) pixels near the top are label 1, near the bottom 0.
  const auto majority = [&](int cy) {
    int votes[2] = {0, 0};
    for (int y = cy - 10; y <= cy + 10; ++y)
      for (int x = 90; x <= 110; ++x) {
        const Rgb p = pixel(im, x, y);
        if (std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) >= 8) ++votes[closest_label(p, 2)];
      }
    return votes[1] > 4 * votes[0] ? 1 : votes[0] > 4 * votes[1] ? 0 : -1;
  };
  EXPECT_EQ(majority(30), 1);
  EXPECT_EQ(majority(130), 0);
}

TEST(Render, IsoViewKeepsZUp) {
  const SurfaceMesh m = icosphere(3);
  const Image im = render_labels(m, SiteKind::vertex, split_by_z(m), options(300, 300, RenderOptions::View::iso));
  EXPECT_EQ(closest_label(pixel(im, 150, 40), 2), 1);   // near the top
  EXPECT_EQ(closest_label(pixel(im, 150, 262), 2), 0);  // near the bottom
}

TEST(Render, SizeHonoured) {
  const SurfaceMesh m = icosphere(1);
  for (const auto& [w, h] : {std::pair{1, 1}, {123, 45}, {17, 300}}) {
    const Image im = render_labels(m, SiteKind::vertex, split_by_z(m), options(w, h, RenderOptions::View::iso));
    EXPECT_EQ(im.width, w);
    EXPECT_EQ(im.height, h);
    EXPECT_EQ(im.rgb.size(), std::size_t(w) * std::size_t(h) * 3);
  }
}

TEST(Render, ScalarRampRedOnTopBlueAtBottom) {
  const SurfaceMesh m = icosphere(3);
  Eigen::VectorXd y(m.number_of_vertices());
  for (const auto v : m.vertices()) y[v.idx()] = m.point(v).z();
  // One huge outlier does not wash out the map (1st-99th percentile clamp).
  y[0] = 1e9;
  RenderOptions bare = options(200, 160);
  bare.legend = false;
  const Image im = render_scalar(m, y, bare);
  const Rgb top = pixel(im, 100, 80 - 60), bottom = pixel(im, 100, 80 + 60), middle = pixel(im, 100, 80);
  EXPECT_GT(top[0], top[2] + 60) << top[0] << " " << top[2];
  EXPECT_GT(bottom[2], 2 * bottom[0]) << bottom[0] << " " << bottom[2];  // lit from above: darker
  // The middle of the ramp is the pale middle of the map.
  EXPECT_LT(std::abs(middle[0] - middle[2]), 40);
  EXPECT_GT(middle[1], 150);
  // Never black lines on a field.
  for (int r = 0; r < im.height; ++r) ASSERT_FALSE(is_black(pixel(im, 100, r)));
  // A constant field is drawn in one colour (shaded).
  const Image flat = render_scalar(m, Eigen::VectorXd::Constant(y.size(), 3.0), options(50, 50));
  EXPECT_EQ(closest_label(pixel(flat, 25, 25), 8), 7);  // the grey of the palette
}

TEST(Render, DefaultUpIsYSoATallYShapeStandsUpright) {
  // A box 4 tall along y, its top half labelled 1.
  const SurfaceMesh m = box(1, 4, 1);
  std::vector<std::uint8_t> labels;
  for (const auto v : m.vertices()) labels.push_back(m.point(v).y() > 2 ? 1 : 0);
  const Image im = render_labels(m, SiteKind::vertex, labels, sized(300, 300));
  const auto [x0, y0, x1, y1] = covered_box(im);
  ASSERT_GE(x1, x0);
  EXPECT_GT(y1 - y0, 2 * (x1 - x0)) << x0 << " " << y0 << " " << x1 << " " << y1;
  // Label 1 (high y) at the top of the picture, 0 at the bottom.
  const int cx = (x0 + x1) / 2;
  EXPECT_EQ(closest_label(pixel(im, cx, y0 + 10), 2), 1);
  EXPECT_EQ(closest_label(pixel(im, cx, y1 - 10), 2), 0);
}

TEST(Render, UpAndNamedViewsFollowTheUpAxis) {
  // The same tall box along each axis, drawn with that axis up and each named view:
  // always taller than wide (top: seen along the box, a square).
  for (const auto up : {RenderOptions::Up::x, RenderOptions::Up::y, RenderOptions::Up::z}) {
    const SurfaceMesh m = up == RenderOptions::Up::x ? box(4, 1, 1) : up == RenderOptions::Up::y ? box(1, 4, 1) : box(1, 1, 4);
    for (const auto view : {RenderOptions::View::front, RenderOptions::View::side, RenderOptions::View::iso}) {
      RenderOptions o = sized(200, 200);
      o.up = up, o.view = view;
      const auto [x0, y0, x1, y1] = covered_box(render_labels(m, SiteKind::vertex, std::vector<std::uint8_t>(8, 0), o));
      EXPECT_GT(y1 - y0, 2 * (x1 - x0)) << int(up) << " " << int(view);
    }
    RenderOptions o = sized(200, 200);
    o.up = up, o.view = RenderOptions::View::top;
    const auto [x0, y0, x1, y1] = covered_box(render_labels(m, SiteKind::vertex, std::vector<std::uint8_t>(8, 0), o));
    EXPECT_NEAR(y1 - y0, x1 - x0, 2) << int(up);
  }
}

TEST(Render, DefaultViewFacesAFlatPlate) {
  // A thin plate 4 wide (z) and 3 high (y), 0.02 thick along x: the default view
  // sees it face-on, filling most of a 4:3 picture; iso sees it at a slant.
  const SurfaceMesh m = box(0.02, 3, 4);
  const std::vector<std::uint8_t> labels(8, 0);
  const double seen = covered_fraction(render_labels(m, SiteKind::vertex, labels, sized(400, 300)));
  EXPECT_GT(seen, 0.7);
  RenderOptions iso = sized(400, 300);
  iso.view = RenderOptions::View::iso;
  EXPECT_LT(covered_fraction(render_labels(m, SiteKind::vertex, labels, iso)), 0.6);
  // Lying flat (thin along y, the up axis): seen from the top.
  const SurfaceMesh lying = box(4, 0.02, 3);
  EXPECT_GT(covered_fraction(render_labels(lying, SiteKind::vertex, labels, sized(400, 300))), 0.7);
  // A cube is seen iso: three faces, so the default view is not face-on.
  const SurfaceMesh cube = box(1, 1, 1);
  const auto [x0, y0, x1, y1] = covered_box(render_labels(cube, SiteKind::vertex, labels, sized(300, 300)));
  EXPECT_NE(y1 - y0, x1 - x0);
}

TEST(Render, CubeFacesAreFlatByDefault) {
  // Default shading (crease angle 30 degrees): each face of a cube is one shade,
  // the three visible faces differ; smooth shading (180) varies across a face.
  const SurfaceMesh cube = box(1, 1, 1);
  const std::vector<std::uint8_t> labels(8, 0);
  const auto shades = [&](const RenderOptions& o) {
    const Image im = render_labels(cube, SiteKind::vertex, labels, o);
    std::set<Rgb> seen;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x)
        if (const Rgb p = pixel(im, x, y); !is_background(p)) seen.insert(p);
    return seen.size();
  };
  RenderOptions o = sized(200, 200);
  o.view = RenderOptions::View::iso;
  const std::size_t flat = shades(o);
  EXPECT_GE(flat, 3u);
  EXPECT_LE(flat, 6u);  // 3 faces, a rounding step each at most
  o.crease_degrees = 180;
  EXPECT_GT(shades(o), 20u);
  o.crease_degrees = 0;
  EXPECT_LE(shades(o), 6u);
  // A sphere's smooth parts stay smooth under the default crease angle.
  const SurfaceMesh sphere = icosphere(3);
  RenderOptions d = options(200, 160);
  RenderOptions g = d;
  g.crease_degrees = 180;
  const auto labels_s = split_by_z(sphere);
  EXPECT_EQ(render_labels(sphere, SiteKind::vertex, labels_s, d).rgb,
            render_labels(sphere, SiteKind::vertex, labels_s, g).rgb);
}

TEST(Render, PaletteHasTwentyFourDistinctColours) {
  for (unsigned a = 0; a < 24; ++a)
    for (unsigned b = a + 1; b < 24; ++b) {
      const auto p = label_colour(a), q = label_colour(b);
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += (double(p[k]) - q[k]) * (double(p[k]) - q[k]);
      EXPECT_GT(std::sqrt(d2), 20.0) << a << " " << b;
    }
  EXPECT_EQ(label_colour(24), label_colour(0));
  // A labelling with 20 labels shows 20 colours.
  const SurfaceMesh m = icosphere(3);
  std::vector<std::uint8_t> faces;
  for (const auto f : m.faces()) {
    const auto p = m.point(m.target(m.halfedge(f)));
    faces.push_back(std::uint8_t(std::min(19.0, std::floor((std::atan2(p.y(), p.x()) + std::numbers::pi) / (2 * std::numbers::pi) * 20))));
  }
  RenderOptions top = options(400, 400, RenderOptions::View::top);
  top.label_edges = false;
  top.crease_degrees = 0;
  const Image im = render_labels(m, SiteKind::face, faces, top);
  std::set<int> found;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (const Rgb p = pixel(im, x, y); !is_background(p)) found.insert(closest_label(p, 24));
  EXPECT_GE(found.size(), 20u);
}

TEST(Render, ScalarLegendBarAndNumbers) {
  const SurfaceMesh m = icosphere(3);
  Eigen::VectorXd y(m.number_of_vertices());
  for (const auto v : m.vertices()) y[v.idx()] = m.point(v).z();
  const Image im = render_scalar(m, y, sized(300, 240));
  // The bottom band: blue at the left end of the bar, red at the right, black digits under it.
  int blue = 0, red = 0, black = 0;
  for (int row = 240 - 30; row < 240; ++row)
    for (int x = 0; x < 300; ++x) {
      const Rgb p = pixel(im, x, row);
      if (x < 60 && p[2] > p[0] + 80) ++blue;
      if (x > 240 && p[0] > p[2] + 80) ++red;
      black += is_black(p);
    }
  EXPECT_GT(blue, 50);
  EXPECT_GT(red, 50);
  EXPECT_GT(black, 20);
  // The numbers differ with the range; none without a legend.
  Eigen::VectorXd z = 1000.0 * y;
  EXPECT_NE(render_scalar(m, z, sized(300, 240)).rgb, im.rgb);
  RenderOptions off = sized(300, 240);
  off.legend = false;
  const Image bare = render_scalar(m, y, off);
  for (int row = 0; row < 240; ++row)
    for (int x = 0; x < 300; ++x) ASSERT_FALSE(is_black(pixel(bare, x, row)));
}

TEST(Render, EdgeLabelsAreColouredLinesOnAGreySurface) {
  // Label 1 on the edges of a ring round the equator only: every vertex has a
  // majority of label-0 edges, yet the ring shows in label 1's colour.
  const SurfaceMesh m = icosphere(3);
  std::vector<std::uint8_t> edges;
  std::size_t ring = 0;
  for (const auto& [a, b] : edge_vertex_pairs(m)) {
    const bool on = std::abs(m.point(SurfaceMesh::Vertex_index(a)).z()) < 0.2 &&
                    std::abs(m.point(SurfaceMesh::Vertex_index(b)).z()) < 0.2;
    edges.push_back(on ? 1 : 0);
    ring += on;
  }
  ASSERT_GT(ring, 20u);
  const Image im = render_labels(m, SiteKind::edge, edges, options(300, 300));
  int one = 0, zero = 0, grey = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const Rgb p = pixel(im, x, y);
      if (is_background(p)) continue;
      const int spread = std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]});
      if (spread < 8) ++grey;
      else if (closest_label(p, 2) == 1 && y > 120 && y < 180) ++one;
      else if (closest_label(p, 2) == 0) ++zero;
    }
  EXPECT_GT(one, 200);
  EXPECT_GT(zero, 200);
  EXPECT_GT(grey, 5000);
}

TEST(Render, Errors) {
  using mrf::test::error_of;
  const SurfaceMesh m = icosphere(1);
  const auto labels = split_by_z(m);
  EXPECT_CONTAINS(error_of([&] { render_labels(SurfaceMesh(), SiteKind::vertex, {}, {}); }), "no faces");
  EXPECT_CONTAINS(error_of([&] { render_labels(m, SiteKind::vertex, labels, options(0, 10)); }), "0x10");
  EXPECT_CONTAINS(error_of([&] { render_labels(m, SiteKind::vertex, labels, options(16385, 10)); }), "16385x10");
  EXPECT_CONTAINS(error_of([&] { render_labels(m, SiteKind::vertex, std::vector<std::uint8_t>(3, 0), {}); }),
                  "3 labels for 42 vertices");
  EXPECT_CONTAINS(error_of([&] { render_colored(m, {{1, 2, 3}}, true, {}); }), "1 colours for 80 faces");
  SurfaceMesh bad = m;
  bad.point(SurfaceMesh::Vertex_index(5)) = Point(0, std::numeric_limits<double>::quiet_NaN(), 0);
  EXPECT_CONTAINS(error_of([&] { render_labels(bad, SiteKind::vertex, labels, {}); }), "vertex 5");
  Eigen::VectorXd v = Eigen::VectorXd::Zero(42);
  v[7] = std::numeric_limits<double>::infinity();
  EXPECT_CONTAINS(error_of([&] { render_scalar(m, v, {}); }), "vertex 7");
  EXPECT_CONTAINS(error_of([&] { render_scalar(m, Eigen::VectorXd::Zero(3), {}); }), "3 values for 42 vertices");
}

TEST(Render, PngRoundTrip) {
  mrf::test::TempDir dir;
  const SurfaceMesh m = icosphere(2);
  const Image im = render_labels(m, SiteKind::vertex, split_by_z(m), options(97, 61, RenderOptions::View::iso));
  const std::string path = dir / "view.png";
  write_png(path, im);
  const Decoded d = read_png(path);
  EXPECT_EQ(d.width, 97);
  EXPECT_EQ(d.height, 61);
  ASSERT_EQ(d.rgb.size(), im.rgb.size());
  for (const auto& [x, y] : {std::pair{0, 0}, {48, 30}, {48, 15}, {48, 45}, {96, 60}})
    for (int k = 0; k < 3; ++k) EXPECT_EQ(d.rgb[3 * (y * 97 + x) + k], im.rgb[3 * (y * 97 + x) + k]) << x << " " << y;
  EXPECT_EQ(d.rgb, im.rgb);
  // Overwriting works; no temporary file is left behind.
  write_png(path, im);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator()), 1);
  // Errors name the path and leave nothing.
  EXPECT_CONTAINS(mrf::test::error_of([&] { write_png(dir / "missing/view.png", im); }), "missing/view.png");
  Image broken = im;
  broken.rgb.pop_back();
  EXPECT_CONTAINS(mrf::test::error_of([&] { write_png(dir / "b.png", broken); }), "b.png");
  EXPECT_FALSE(std::filesystem::exists(dir / "b.png"));
}
