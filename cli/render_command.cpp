// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmrf render`: a PNG picture of a labelled mesh or of a vertex scalar field.

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/mesh/element_attribute.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/render.hpp>
#include <mrf/text_io.hpp>

#include "commands.hpp"
#include "common.hpp"
#include "render_options.hpp"

namespace meshmrf_cli {
namespace {

struct RenderArgs {
  std::string mesh, out, scalar;
  PictureArgs picture;
  bool no_edges = false, no_legend = false, quiet = false;
};

// The "label" property of a PLY written by `meshmrf label --out`: per face if
// present, else per vertex.
std::vector<std::uint8_t> read_labels(const mrf::mesh::MeshInput& input, mrf::mesh::SiteKind& kind) {
  const auto has = [](const std::vector<std::string>& names) {
    for (const std::string& n : names)
      if (n == "label") return true;
    return false;
  };
  if (has(mrf::mesh::ply_face_property_names(input.mesh))) kind = mrf::mesh::SiteKind::face;
  else if (has(mrf::mesh::ply_vertex_property_names(input.mesh))) kind = mrf::mesh::SiteKind::vertex;
  else
    throw mrf::Error(input.path + ": no per-face or per-vertex 'label' property (write one with meshmrf label "
                                  "--out, or render a field with --scalar)");
  const Eigen::MatrixXd y = mrf::mesh::element_attribute(input, kind, "ply:label");
  std::vector<std::uint8_t> labels(static_cast<std::size_t>(y.rows()));
  for (Eigen::Index i = 0; i < y.rows(); ++i) {
    const double v = y(i, 0);
    if (!(v >= 0 && v <= 255 && v == std::floor(v))) {
      char value[32];
      std::snprintf(value, sizeof value, "%.17g", v);
      throw mrf::Error(input.path + ": " + std::string(mrf::mesh::to_string(kind)) + " " + std::to_string(i) +
                       " has label " + value + ", expected an integer 0..255");
    }
    labels[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v);
  }
  return labels;
}

int run_render(const RenderArgs& a) {
  Progress progress(a.quiet);
  mrf::mesh::RenderOptions o = render_options(a.picture, "");
  o.label_edges = !a.no_edges;
  o.legend = !a.no_legend;
  check_outputs({a.out}, {a.mesh, a.scalar});
  picture_format("-o", a.out, {PictureFormat::png});
  progress.line("reading " + a.mesh);
  const mrf::mesh::MeshInput input = mrf::mesh::read_mesh(a.mesh);
  for (const std::string& w : input.warnings) progress.warning(w);
  if (input.mesh.number_of_faces() == 0) throw mrf::Error(a.mesh + ": no faces to draw");
  mrf::mesh::Image image;
  if (!a.scalar.empty()) {
    const Eigen::MatrixXd v = mrf::read_matrix_file(a.scalar, input.mesh.number_of_vertices(), "vertex");
    if (v.cols() != 1)
      throw mrf::Error(a.scalar + ": " + std::to_string(v.cols()) + " columns, expected 1 (one value per vertex)");
    image = mrf::mesh::render_scalar(input.mesh, v.col(0), o);
  } else {
    mrf::mesh::SiteKind kind = mrf::mesh::SiteKind::vertex;
    const std::vector<std::uint8_t> labels = read_labels(input, kind);
    progress.line("rendering " + std::string(mrf::mesh::to_string(kind)) + " labels");
    image = mrf::mesh::render_labels(input.mesh, kind, labels, o);
  }
  mrf::mesh::write_png(a.out, image);
  progress.line("wrote " + a.out);
  return 0;
}

}  // namespace

std::function<int()> add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Draw a PNG of a mesh labelled by `meshmrf label --out` (face labels if present, else vertex "
                "labels), or of a per-vertex scalar field (--scalar)");
  cmd->add_option("mesh", args->mesh, "Labelled PLY (or, with --scalar, any mesh: .off, .ply, .obj, .stl)")
      ->required();
  cmd->add_option("-o,--out", args->out, "Output PNG (.png, or - for standard output)")->required();
  add_picture_options(cmd, args->picture, "", true);
  cmd->add_flag("--no-edges", args->no_edges, "No black lines where labels change");
  cmd->add_flag("--no-legend", args->no_legend, "With --scalar: no colour bar with the numbers at its ends");
  cmd->add_option("--scalar", args->scalar,
                  "Draw this per-vertex field instead of labels (one value per line, vertex order; blue-white-red "
                  "over the 1st to 99th percentile)");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  return [args] { return run_render(*args); };
}

}  // namespace meshmrf_cli
