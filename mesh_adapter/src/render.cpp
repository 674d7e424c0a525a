// SPDX-License-Identifier: GPL-3.0-or-later
// The pictures of render.hpp as scenes for the rasteriser (rasteriser.cpp).
#include <mrf/mesh/render.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/mesh/palette.hpp>

#include "render_internal.hpp"

namespace mrf::mesh {
namespace {

using detail::Colour;
using detail::Scene;

std::vector<std::uint32_t> colour_keys(const std::vector<Colour>& colours) {
  std::vector<std::uint32_t> keys(colours.size());
  for (std::size_t i = 0; i < colours.size(); ++i)
    keys[i] = std::uint32_t(colours[i][0]) << 16 | std::uint32_t(colours[i][1]) << 8 | colours[i][2];
  return keys;
}

}  // namespace

Image render_colored(const SurfaceMesh& mesh, const std::vector<std::array<std::uint8_t, 3>>& colours,
                     bool per_face, const RenderOptions& options) {
  const std::vector<std::uint32_t> keys = options.label_edges ? colour_keys(colours) : std::vector<std::uint32_t>{};
  Scene s;
  s.mesh = &mesh;
  s.colours = colours;
  s.per_face = per_face;
  s.keys = keys;
  return detail::render(s, options);
}

Image render_labels(const SurfaceMesh& mesh, SiteKind kind, std::span<const std::uint8_t> labels,
                    const RenderOptions& options) {
  if (mesh.has_garbage()) throw Error("render: mesh has removed elements");
  const std::size_t n = site_count(mesh, kind);
  if (labels.size() != n) {
    const std::string noun = kind == SiteKind::vertex ? (n == 1 ? "vertex" : "vertices")
                                                      : std::string(to_string(kind)) + (n == 1 ? "" : "s");
    throw Error("render: " + std::to_string(labels.size()) + " labels for " + std::to_string(n) + " " + noun);
  }
  if (kind == SiteKind::edge) {
    // Coloured lines over a neutral surface.
    const std::vector<std::array<std::uint32_t, 2>> pairs = edge_vertex_pairs(mesh);
    std::vector<Colour> edge_colours(labels.size());
    for (std::size_t i = 0; i < labels.size(); ++i) edge_colours[i] = label_colour(labels[i]);
    const std::vector<Colour> grey(mesh.number_of_vertices(), Colour{215, 215, 215});
    Scene s;
    s.mesh = &mesh;
    s.colours = grey;
    s.edge_lines = pairs;
    s.edge_colours = edge_colours;
    return detail::render(s, options);
  }
  std::vector<Colour> colours(labels.size());
  std::vector<std::uint32_t> keys(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) colours[i] = label_colour(labels[i]), keys[i] = labels[i];
  Scene s;
  s.mesh = &mesh;
  s.colours = colours;
  s.per_face = kind == SiteKind::face;
  s.crisp = true;
  s.keys = keys;
  return detail::render(s, options);
}

Image render_confidence(const SurfaceMesh& mesh, SiteKind kind, std::span<const double> confidence,
                        std::span<const std::uint8_t> labels, const RenderOptions& options) {
  if (mesh.has_garbage()) throw Error("render: mesh has removed elements");
  if (kind == SiteKind::edge) throw Error("render: confidence is drawn per vertex or per face, not per edge");
  const std::size_t n = site_count(mesh, kind);
  const std::string noun = kind == SiteKind::vertex ? (n == 1 ? "vertex" : "vertices") : (n == 1 ? "face" : "faces");
  if (confidence.size() != n)
    throw Error("render: " + std::to_string(confidence.size()) + " confidence values for " + std::to_string(n) + " " +
                noun);
  if (!labels.empty() && labels.size() != n)
    throw Error("render: " + std::to_string(labels.size()) + " labels for " + std::to_string(n) + " " + noun);
  std::vector<Colour> colours(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(confidence[i] >= 0.0 && confidence[i] <= 1.0))
      throw Error("render: " + std::string(to_string(kind)) + " " + std::to_string(i) +
                  " has a confidence outside [0, 1]");
    colours[i] = detail::confidence_ramp(confidence[i]);
  }
  std::vector<std::uint32_t> keys;
  if (options.label_edges) keys.assign(labels.begin(), labels.end());
  const detail::Legend legend =
      options.legend ? detail::legend_layout(options.width, options.height) : detail::Legend{};
  Scene s;
  s.mesh = &mesh;
  s.colours = colours;
  s.per_face = kind == SiteKind::face;
  s.keys = keys;
  s.bottom_band = legend.band;
  Image image = detail::render(s, options);
  if (legend.band > 0) detail::draw_legend(image, legend, 0.0, 1.0, detail::confidence_ramp);
  return image;
}

Image render_scalar(const SurfaceMesh& mesh, const Eigen::VectorXd& vertex_values, const RenderOptions& options) {
  const std::size_t nv = mesh.number_of_vertices();
  if (std::size_t(vertex_values.size()) != nv)
    throw Error("render: " + std::to_string(vertex_values.size()) + " values for " + std::to_string(nv) +
                " vertices");
  for (Eigen::Index i = 0; i < vertex_values.size(); ++i)
    if (!std::isfinite(vertex_values[i]))
      throw Error("render: vertex " + std::to_string(i) + " has a non-finite value");
  std::vector<Colour> colours(nv, detail::cool_warm(0.5));
  double lo = 0.0, hi = 0.0;
  if (nv > 0) {
    std::vector<double> sorted(vertex_values.data(), vertex_values.data() + nv);
    std::sort(sorted.begin(), sorted.end());
    // Nearest-rank percentiles: rank ceil(p n), 1-based.
    const auto rank = [&](double p) {
      const auto r = std::size_t(std::ceil(p * double(nv)));
      return sorted[std::clamp<std::size_t>(r, 1, nv) - 1];
    };
    lo = rank(0.01), hi = rank(0.99);
    if (!(hi > lo)) lo = sorted.front(), hi = sorted.back();
    if (hi > lo)
      for (std::size_t i = 0; i < nv; ++i)
        colours[i] = detail::cool_warm((vertex_values[Eigen::Index(i)] - lo) / (hi - lo));
  }
  const detail::Legend legend =
      options.legend ? detail::legend_layout(options.width, options.height) : detail::Legend{};
  Scene s;
  s.mesh = &mesh;
  s.colours = colours;
  s.bottom_band = legend.band;
  Image image = detail::render(s, options);
  if (legend.band > 0) detail::draw_legend(image, legend, lo, hi);
  return image;
}

}  // namespace mrf::mesh
