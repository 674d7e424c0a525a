// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmrf attribute`: compute a geometric vertex attribute, or the faces'
// shape diameter function, and write it.

#include <chrono>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>
#include <ostream>
#include <string>

#include <mrf/error.hpp>
#include <mrf/mesh/attribute_spec.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/render.hpp>
#include <mrf/mesh/shape_diameter.hpp>
#include <mrf/text_io.hpp>

#include "commands.hpp"
#include "common.hpp"
#include "render_options.hpp"

namespace meshmrf_cli {
namespace {

struct AttributeArgs {
  std::string mesh, kind = "curvature", measure, radius, out, render;
  int rays = 25;        // sdf
  double cone = 120.0;  // sdf, degrees
  PictureArgs picture;  // --render-size, --render-view, --render-up
  int threads = 0;
  bool quiet = false;
};

// The shape diameter function: one value per face; drawn as the mean of each
// vertex's faces.
int run_sdf(const AttributeArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  Progress progress(a.quiet);
  if (!a.measure.empty() || !a.radius.empty())
    throw mrf::Error("--kind sdf takes --rays and --cone, not --measure or --radius");
  check_outputs({a.out, a.render}, {a.mesh});
  if (!a.render.empty()) picture_format("--render", a.render, {PictureFormat::png});
  const mrf::mesh::RenderOptions picture = render_options(a.picture, "render-");
  progress.line("reading " + a.mesh);
  const mrf::mesh::MeshInput input = mrf::mesh::read_mesh(a.mesh);
  for (const std::string& w : input.warnings) progress.warning(w);
  mrf::mesh::ShapeDiameterOptions o;
  o.rays = a.rays;
  o.cone_angle = a.cone * std::numbers::pi / 180;
  o.threads = static_cast<unsigned>(a.threads);
  progress.line("computing the shape diameter function (" + std::to_string(a.rays) + " rays per face)");
  mrf::mesh::ShapeDiameterResult r;
  try {
    r = mrf::mesh::shape_diameter(input.mesh, o);
  } catch (const mrf::Error& e) {
    throw mrf::Error(a.mesh + ": " + e.what());
  }
  if (r.degenerate_faces) progress.warning(std::to_string(r.degenerate_faces) + " degenerate faces cast no ray");
  if (r.faces_without_value)
    progress.warning(std::to_string(r.faces_without_value) + " faces had no ray meeting the mesh from inside");
  char line[160];
  std::snprintf(line, sizeof line, "sdf: %zu faces, %zu of %zu rays counted", r.values.size(), r.rays_counted,
                r.rays_cast);
  progress.line(line);
  OutputSet written;
  if (!a.out.empty()) {
    mrf::write_file_atomically(
        a.out,
        [&](std::ostream& os) {
          char buf[32];
          for (const double v : r.values) os << (std::snprintf(buf, sizeof buf, "%.17g\n", v), buf);
        },
        false);
    written.add(a.out);
  }
  if (!a.render.empty()) {
    const auto& m = input.mesh;
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m.number_of_vertices())), count = sum;
    for (const auto f : m.faces())
      for (const auto v : m.vertices_around_face(m.halfedge(f))) sum[v.idx()] += r.values[f.idx()], count[v.idx()] += 1;
    mrf::mesh::write_png(a.render, mrf::mesh::render_scalar(m, sum.cwiseQuotient(count.cwiseMax(1.0)), picture));
    written.add(a.render);
  }
  written.commit();
  char done[96];
  std::snprintf(done, sizeof done, "done in %.3f s", seconds_since(start));
  progress.line(done);
  if (!a.out.empty()) progress.line("wrote " + a.out);
  if (!a.render.empty()) progress.line("wrote " + a.render);
  return 0;
}

int run_attribute(const AttributeArgs& a) {
  if (a.kind == "sdf") return run_sdf(a);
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
  if (!a.out.empty()) {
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
    written.add(a.out);
  }
  if (!a.render.empty()) {
    mrf::mesh::write_png(a.render, mrf::mesh::render_scalar(input.mesh, values, picture));
    written.add(a.render);
  }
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
      "attribute",
      "Compute a per-vertex curvature or roughness field of MESH (one value per line, vertex order), or its faces' "
      "shape diameter function (--kind sdf: one value per line, face order)");
  cmd->add_option("mesh", args->mesh, "Input mesh (.off, .ply, .obj, .stl)")->required();
  std::vector<std::string> kinds = mrf::enum_names(mrf::mesh::attribute_kind_names);
  kinds.push_back("sdf");
  cmd->add_option("--kind", args->kind,
                  mrf::enum_help(mrf::mesh::attribute_kind_names) +
                      ", sdf (the faces' shape diameter function, docs/attributes.md)")
      ->capture_default_str()
      ->check(CLI::IsMember(kinds));
  cmd->add_option("--measure", args->measure,
                  mrf::enum_help(mrf::mesh::curvature_measure_names) +
                      "; curvature kinds only (roughness has no measure)");
  cmd->add_option("--radius", args->radius,
                  "Neighbourhood radius P as a fraction of the bounding box's largest side, 0 to 10 (default 0 = "
                  "the ring neighbourhood: 1-ring; 2-ring for curvature-jet)");
  cmd->add_option("--rays", args->rays, "sdf: rays per face")->capture_default_str()->check(CLI::Range(1, 1024));
  cmd->add_option("--cone", args->cone, "sdf: opening angle of the cone of rays, degrees")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 180.0));
  cmd->add_option("-o,--out", args->out, "Write the values, one per line in vertex order (face order for sdf)");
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
