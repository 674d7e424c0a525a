// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file render.hpp
/// Off-screen pictures of a mesh coloured by labels or by a scalar field: a
/// small z-buffer software rasteriser (no GPU, no window) and PNG output.
///
/// Camera: orthographic, with a chosen world axis up (+y by default, as most
/// viewers assume; +z for CAD meshes). With up u, the front axis f and the
/// right axis r are (up y: f = +z, r = +x), (up z: f = -y, r = +x), (up x:
/// f = -z, r = +y), so that r x u = f. The views look at the mesh from +f
/// (front: r to the right, u up), from +r (side: -f to the right, u up), from
/// +u (top: r to the right, -f up: the front at the bottom) and from
/// f + r + u (iso: front, right side and top visible, u up). The projected
/// bounding box of the vertices is centred and scaled to fill the picture
/// less a margin of 5% of its smaller side on every side (and less the legend
/// band of render_scalar).
///
/// Shading: one light from the camera's upper left (the view direction tilted
/// by 0.4 towards screen up and 0.3 towards screen left, so that the three
/// faces of a cube seen iso differ), two-sided Lambert plus ambient, intensity
/// 0.25 + 0.75 |n . l|, so back faces of open meshes are lit too. The normal
/// at a face's corner is the sum of the (Newell, area-weighted) normals of the
/// faces around that vertex whose normal is within the crease angle of this
/// face's, interpolated per pixel: smooth over curved parts, flat on both
/// sides of a sharp edge. Polygons are drawn as fans of triangles from their
/// first vertex.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <mrf/enum_names.hpp>
#include <mrf/mesh/element_sites.hpp>
#include <mrf/mesh/surface_mesh.hpp>

namespace mrf::mesh {

/// How to draw a picture.
struct RenderOptions {
  /// Picture size in pixels, each 1..16384.
  int width = 1024, height = 768;
  /// World axis drawn upwards (see the file comment).
  enum class Up { x, y, z } up = Up::y;
  /// Direction the mesh is seen from, relative to up (see the file comment).
  /// automatic: iso, unless front, side or top shows at least 1.1 times the
  /// projected area of iso; then the largest of those three (ties: front, side,
  /// top). The projected area along d is (1/2) sum_f area_f |n_f . d|, the
  /// area of the silhouette for a closed convex mesh: a flat plate is seen
  /// face-on, a bulky shape iso. Deterministic (depends only on the mesh).
  enum class View { automatic, front, side, top, iso } view = View::automatic;
  /// Crease angle in degrees, 0..180: corner normals average the faces around
  /// the vertex whose normals differ by at most this from the face's own.
  /// 0 draws every face flat, 180 smooths over every edge (Gouraud).
  double crease_degrees = 30.0;
  /// Black lines where labels change (ignored by render_scalar).
  bool label_edges = true;
  /// A colour bar with the numbers at its ends under the picture (render_scalar
  /// only).
  bool legend = true;
  /// Colour of the pixels the mesh does not cover.
  std::array<std::uint8_t, 3> background{255, 255, 255};
};

/// The names of the up axes, with the front each gives (see the file comment).
inline constexpr std::array<EnumName<RenderOptions::Up>, 3> render_up_names{{
    {RenderOptions::Up::x, "x", "front from -z, y to the right"},
    {RenderOptions::Up::y, "y", "front seen from +z, x to the right"},
    {RenderOptions::Up::z, "z", "front from -y, x to the right; CAD meshes"},
}};

/// The names of the views ("auto" for automatic; see RenderOptions::view).
inline constexpr std::array<EnumName<RenderOptions::View>, 5> render_view_names{{
    {RenderOptions::View::automatic, "auto",
     "iso, or front, side or top where that shows 1.1 times iso's projected area: a flat object face-on"},
    {RenderOptions::View::front, "front", ""},
    {RenderOptions::View::side, "side", ""},
    {RenderOptions::View::top, "top", ""},
    {RenderOptions::View::iso, "iso", "front, right and top"},
}};

/// An 8-bit RGB picture, rows from top to bottom, 3 bytes per pixel.
struct Image {
  int width = 0, height = 0;
  /// width * height * 3 bytes; pixel (x, y) starts at 3 * (y * width + x).
  std::vector<std::uint8_t> rgb;
};

/// Draws mesh with one colour per vertex or one per face.
///
/// Per-vertex colours are interpolated linearly over each triangle; per-face
/// colours fill the face. With options.label_edges, black lines (1 px, 2 px
/// from 600 px on the picture's smaller side, depth-tested) mark where the
/// colour changes: for face colours along the edges between two faces of
/// different colours; for vertex colours along the curve through the
/// midpoints of the edges whose endpoints differ (in a triangle with three
/// colours, from each such midpoint to the centroid). Border edges get no line.
///
/// \param mesh     mesh without removed elements, with at least one face
/// \param colours  #V colours (per_face false) or #F colours (per_face true)
/// \param per_face whether colours belong to faces
/// \param options  picture size, view, shading, lines, background
/// \returns options.width by options.height picture
/// \throws mrf::Error for a mesh without faces or with removed elements, a
///         wrong colour count, a size out of 1..16384, or a non-finite
///         coordinate (naming the vertex)
Image render_colored(const SurfaceMesh& mesh, const std::vector<std::array<std::uint8_t, 3>>& colours,
                     bool per_face, const RenderOptions& options);

/// Draws the labels of one kind of site in the colours of label_colour
/// (palette.hpp). Face labels fill their faces, lines between faces of
/// different labels. Vertex labels are drawn without blending: each pixel of a
/// triangle takes the label with the largest sum of barycentric weights of
/// the corners carrying it, so a region ends exactly at the label-change line
/// of render_colored (through the midpoints of the edges whose endpoint labels
/// differ). Edge labels are drawn as lines in their colours (1 px wide, 2 px
/// from 600 px on the picture's smaller side, depth-tested) over the surface
/// in a neutral light grey; no label-change lines then.
/// Lines compare labels, not colours (labels 0 and 24 share a colour).
///
/// \param labels  site_count(mesh, kind) labels in site order
/// \throws mrf::Error as render_colored, or for a wrong label count
Image render_labels(const SurfaceMesh& mesh, SiteKind kind, std::span<const std::uint8_t> labels,
                    const RenderOptions& options);

/// Draws a per-vertex scalar field with a blue-white-red colour map (Moreland's
/// cool-warm), interpolated over each triangle. The map spans [lo, hi], the
/// 1st and 99th percentiles of the values (nearest rank), so that a few
/// outliers do not wash out the rest; values outside are clamped to the end
/// colours. If lo == hi the map spans [min, max], and a constant field is
/// drawn in the middle colour. No lines are drawn. With options.legend a band
/// at the bottom of the picture holds a horizontal colour bar from lo (left)
/// to hi (right) with both numbers written under its ends (printf %.4g; black
/// digits of a built-in 5x7 bitmap font, scaled by 1 + min(W, H) / 400).
/// Pictures too small for the band (under 40 px high or 60 px wide) have none.
///
/// \param vertex_values  #V finite values, entry i for Vertex_index(i)
/// \throws mrf::Error as render_colored, for a wrong value count, or naming
///         the vertex of a non-finite value
Image render_scalar(const SurfaceMesh& mesh, const Eigen::VectorXd& vertex_values, const RenderOptions& options);

/// Draws the confidence of a labelling, values in [0, 1] per vertex
/// (interpolated over each triangle) or per face, through a ramp from dark
/// purple (0) over red (0.5), orange (0.75) and yellow (0.9) to a pale grey
/// (1), so that the sites a labelling is unsure of stand out. With
/// options.label_edges and labels given, black lines where the labels change
/// (as render_colored draws them between keys); with options.legend, the
/// colour bar of render_scalar from 0 to 1.
///
/// \param kind        vertex or face
/// \param confidence  site_count(mesh, kind) values in [0, 1]
/// \param labels      empty (no lines) or site_count(mesh, kind) labels
/// \throws mrf::Error as render_colored, for edge sites, a wrong count, or
///         naming the element of a value outside [0, 1]
Image render_confidence(const SurfaceMesh& mesh, SiteKind kind, std::span<const double> confidence,
                        std::span<const std::uint8_t> labels, const RenderOptions& options);

/// Writes image as an 8-bit RGB PNG (libpng), as mrf::write_file_atomically
/// writes: a regular file atomically, a pipe or device in place, "-" to
/// standard output.
/// \throws mrf::Error naming path if the image is malformed (size out of
///         1..16384 or rgb not width * height * 3 bytes) or cannot be written
void write_png(const std::string& path, const Image& image);

}  // namespace mrf::mesh
