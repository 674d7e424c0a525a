// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmrf attribute`: compute a geometric vertex attribute and write it.

#include <chrono>
#include <cstdio>
#include <memory>
#include <ostream>
#include <string>

#include <mrf/error.hpp>
#include <mrf/mesh/attribute_spec.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/render.hpp>
#include <mrf/text_io.hpp>

#include "commands.hpp"
#include "common.hpp"
#include "render_options.hpp"

namespace meshmrf_cli {
namespace {

struct AttributeArgs {
  std::string mesh, kind = "curvature", measure, radius, out, render;
  PictureArgs picture;  // --render-size, --render-view, --render-up
  int threads = 0;
  bool quiet = false;
};

int run_attribute(const AttributeArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  Progress progress(a.quiet);
  check_outputs({a.out, a.render}, {a.mesh});
  if (!a.render.empty()) picture_format("--render", a.render, {PictureFormat::png});
  const mrf::mesh::RenderOptions picture = render_options(a.picture, "render-");
  // The options spell a spec KIND:MEASURE:RADIUS, parsed as `label -a` parses
  // it: the same specs are accepted, with the same meaning and messages.
  mrf::mesh::AttributeSpec parsed = mrf::mesh::parse_attribute_spec(a.kind + ":" + a.measure + ":" + a.radius);
  parsed.threads = static_cast<unsigned>(a.threads);
  parsed.on_stage = [&progress](std::string_view s) { progress.line(std::string(s)); };
  progress.line("reading " + a.mesh);
  const mrf::mesh::MeshInput input = mrf::mesh::read_mesh(a.mesh);
  for (const std::string& w : input.warnings) progress.warning(w);
  if (!a.render.empty() && input.mesh.number_of_faces() == 0) throw mrf::Error(a.mesh + ": no faces to draw for --render");
  progress.line("computing " + mrf::mesh::to_string(parsed));
  mrf::mesh::AttributeReport report;
  const Eigen::VectorXd values = mrf::mesh::compute_attribute(input.mesh, parsed, report);
  for (const std::string& w : report.warnings) progress.warning(w);
  char line[256];
  std::snprintf(line, sizeof line, "%s: %s, radius %.6g (%.4g of %.6g), min %.6g, max %.6g, mean %.6g",
                report.spec.c_str(), report.neighbourhood.c_str(), report.radius, report.radius_fraction,
                report.bbox_max_side, values.minCoeff(), values.maxCoeff(), values.mean());
  progress.line(line);
  OutputSet written;
  written.write(a.out, [&] {
    mrf::write_file_atomically(
        a.out,
        [&](std::ostream& os) {
          char buf[32];
          for (Eigen::Index i = 0; i < values.size(); ++i) {
            std::snprintf(buf, sizeof buf, "%.17g\n", values[i]);
            os << buf;
          }
        },
        false);
  });
  written.write(a.render, [&] { mrf::mesh::write_png(a.render, mrf::mesh::render_scalar(input.mesh, values, picture)); });
  written.commit();
  char done[96];
  std::snprintf(done, sizeof done, "done in %.3f s", seconds_since(start));
  progress.line(done);
  if (!a.out.empty()) progress.line("wrote " + a.out);
  if (!a.render.empty()) progress.line("wrote " + a.render);
  return 0;
}

}  // namespace

std::function<int()> add_attribute_command(CLI::App& app) {
  auto args = std::make_shared<AttributeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "attribute", "Compute a per-vertex curvature or roughness field of MESH (one value per line, vertex order)");
  cmd->add_option("mesh", args->mesh, "Input mesh (.off, .ply, .obj, .stl)")->required();
  add_enum_option(cmd, "--kind", args->kind, mrf::mesh::attribute_kind_names, "");
  cmd->add_option("--measure", args->measure,
                  mrf::enum_help(mrf::mesh::curvature_measure_names) +
                      "; curvature kinds only (roughness has no measure)");
  cmd->add_option("--radius", args->radius,
                  "Neighbourhood radius P as a fraction of the bounding box's largest side, 0 to 10 (default 0 = "
                  "the ring neighbourhood: 1-ring; 2-ring for curvature-jet)");
  cmd->add_option("-o,--out", args->out, "Write the values, one per line in vertex order");
  cmd->add_option("--render", args->render,
                  "Write a PNG of the field with a legend, as meshmrf render --scalar draws it (size, view and up "
                  "from --render-size, --render-view, --render-up)");
  add_picture_options(cmd, args->picture, "render-", false);
  add_threads_and_quiet(cmd, args->threads, args->quiet);
  return [args, cmd] {
    require_picture(cmd, "render-", args->render);
    return run_attribute(*args);
  };
}

}  // namespace meshmrf_cli
