// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmrf render`: a PNG picture of a labelled mesh or of a vertex scalar field.

#include <algorithm>
#include <array>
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

// What a labelled mesh is coloured by.
enum class Colouring { labels, confidence };
inline constexpr std::array<mrf::EnumName<Colouring>, 2> colouring_names{{
    {Colouring::labels, "labels", "the 'label' property, one colour per label"},
    {Colouring::confidence, "confidence",
     "the 'quality' property that meshmrf label writes with --confidence or --decision mpm, 0 to 1 on a "
     "purple-red-yellow-grey ramp, lines where labels change"},
}};

struct RenderArgs {
  std::string mesh, out, scalar;
  std::string colour{mrf::enum_name(colouring_names, Colouring::labels)};
  CLI::Option* colour_option = nullptr;
  PictureArgs picture;
  bool no_edges = false, no_legend = false, quiet = false;
};

std::vector<std::uint8_t> read_labels(const mrf::mesh::MeshInput& input, mrf::mesh::SiteKind& kind);

bool has_property(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// The "quality" property of a PLY written by `meshmrf label --out` with the
// marginals (per face if present, else per vertex), and the labels of the
// same elements if it has them (empty otherwise).
std::vector<double> read_confidence(const mrf::mesh::MeshInput& input, mrf::mesh::SiteKind& kind,
                                    std::vector<std::uint8_t>& labels) {
  const std::vector<std::string> face = mrf::mesh::ply_face_property_names(input.mesh),
                                 vertex = mrf::mesh::ply_vertex_property_names(input.mesh);
  if (has_property(face, "quality")) kind = mrf::mesh::SiteKind::face;
  else if (has_property(vertex, "quality")) kind = mrf::mesh::SiteKind::vertex;
  else
    throw mrf::Error(input.path + ": no per-face or per-vertex 'quality' property (meshmrf label --out writes one "
                                  "with --confidence or --decision mpm)");
  const Eigen::MatrixXd y = mrf::mesh::element_attribute(input, kind, "ply:quality");
  std::vector<double> confidence(y.col(0).data(), y.col(0).data() + y.rows());
  for (std::size_t i = 0; i < confidence.size(); ++i)
    if (!(confidence[i] >= 0.0 && confidence[i] <= 1.0)) {
      char value[32];
      std::snprintf(value, sizeof value, "%.17g", confidence[i]);
      throw mrf::Error(input.path + ": " + std::string(mrf::mesh::to_string(kind)) + " " + std::to_string(i) +
                       " has quality " + value + ", expected a confidence in [0, 1]");
    }
  labels.clear();
  if (has_property(kind == mrf::mesh::SiteKind::face ? face : vertex, "label")) {
    mrf::mesh::SiteKind label_kind = kind;
    labels = read_labels(input, label_kind);
    if (label_kind != kind) labels.clear();
  }
  return confidence;
}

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
  if (!a.scalar.empty() && a.colour_option->count() > 0)
    throw mrf::Error("--colour colours a labelled mesh; --scalar draws a field instead: give one of the two");
  const Colouring colouring = mrf::parse_enum(colouring_names, a.colour, "--colour");
  if (!a.scalar.empty()) {
    const Eigen::MatrixXd v = mrf::read_matrix_file(a.scalar, input.mesh.number_of_vertices(), "vertex");
    if (v.cols() != 1)
      throw mrf::Error(a.scalar + ": " + std::to_string(v.cols()) + " columns, expected 1 (one value per vertex)");
    image = mrf::mesh::render_scalar(input.mesh, v.col(0), o);
  } else if (colouring == Colouring::confidence) {
    mrf::mesh::SiteKind kind = mrf::mesh::SiteKind::vertex;
    std::vector<std::uint8_t> labels;
    const std::vector<double> confidence = read_confidence(input, kind, labels);
    progress.line("rendering " + std::string(mrf::mesh::to_string(kind)) + " confidence");
    image = mrf::mesh::render_confidence(input.mesh, kind, confidence, labels, o);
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
  cmd->add_flag("--no-legend", args->no_legend,
                "With --scalar or --colour confidence: no colour bar with the numbers at its ends");
  args->colour_option = add_enum_option(cmd, "--colour", args->colour, colouring_names, "What colours the mesh: ");
  cmd->add_option("--scalar", args->scalar,
                  "Draw this per-vertex field instead of labels (one value per line, vertex order; blue-white-red "
                  "over the 1st to 99th percentile)");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  return [args] { return run_render(*args); };
}

}  // namespace meshmrf_cli
