// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmrf segment`: the parts of a mesh (mrf::mesh::segment), one id per face.

#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/format.hpp>
#include <mrf/mesh/element_sites.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/render.hpp>
#include <mrf/mesh/segment.hpp>
#include <mrf/mesh/write_labelled_elements.hpp>

#include "commands.hpp"
#include "common.hpp"
#include "segment_args.hpp"
#include "render_options.hpp"
#include "report.hpp"
#include "weights.hpp"

namespace meshmrf_cli {
namespace {

// --parts: "auto" (0) or an integer >= 1.
std::size_t parse_parts(const std::string& text) {
  if (text == "auto") return 0;
  std::size_t n = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (ec != std::errc() || end != text.data() + text.size() || n < 1)  // digits only: no sign, no blank
    throw mrf::Error("--parts: expected an integer >= 1 or 'auto', got '" + text + "'");
  return n;
}

int run_segment(SegmentArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  Progress progress(a.quiet);
  const std::vector<std::string> outputs = {a.segments, a.out, a.render, a.report};
  const auto known = a.out.empty() ? std::nullopt : mrf::mesh::mesh_format_of(a.out);
  if (!a.out.empty() && !known && a.out != "-" && !std::filesystem::path(a.out).extension().empty())
    throw mrf::Error("--out " + a.out + ": not a mesh format meshmrf writes (.ply, .off, .obj)");
  const mrf::mesh::MeshFormat format = known.value_or(mrf::mesh::MeshFormat::ply);
  resolve_segment_options(a);
  check_outputs(outputs, {a.mesh, a.options.attribute, a.options.weights.file});
  if (!a.render.empty()) picture_format("--render", a.render, {PictureFormat::png});
  const mrf::mesh::RenderOptions picture = render_options(a.picture, "render-");
  a.options.label.on_stage = [&progress](std::string_view s) { progress.stage(std::string(s)); };

  auto t = std::chrono::steady_clock::now();
  progress.line("reading " + a.mesh);
  const mrf::mesh::MeshInput input = mrf::mesh::read_mesh(a.mesh);
  if (input.mesh.number_of_faces() == 0) throw mrf::Error(a.mesh + ": no faces to segment");
  const double read_s = seconds_since(t);
  progress.line(std::to_string(input.mesh.number_of_vertices()) + " vertices, " +
                std::to_string(input.mesh.number_of_faces()) + " faces");
  for (const std::string& w : input.warnings) progress.warning(w);

  progress.line("attribute " + a.options.attribute);
  const mrf::mesh::SegmentResult result = mrf::mesh::segment(input, a.options);
  if (a.options.weights.scheme != mrf::mesh::WeightScheme::uniform)
    progress.line(weights_line(a.options.weights, result.weights));
  for (const std::string& w : result.labelling.warnings) progress.warning(w);
  progress.line(std::to_string(result.regions) + " regions of " + std::to_string(result.labels) + " labels, " +
                std::to_string(result.count()) + " parts after merging");

  // The mesh outputs colour the parts as labels (one byte each).
  if ((!a.out.empty() || !a.render.empty()) && result.count() > 256)
    throw mrf::Error(std::to_string(result.count()) + " parts: --out and --render draw at most 256 (raise "
                     "--min-part or give --parts)");
  const mrf::Labelling part_labels(result.segments.begin(), result.segments.end());

  t = std::chrono::steady_clock::now();
  OutputSet written;
  written.write(a.segments, [&] {
    write_per_input_element(a.segments, mrf::mesh::input_sites(input, mrf::mesh::SiteKind::face), result.segments);
  });
  written.write(a.out,
                [&] { mrf::mesh::write_labelled_mesh(a.out, input, mrf::mesh::SiteKind::face, part_labels, format); });
  const double write_s = seconds_since(t);
  t = std::chrono::steady_clock::now();
  written.write(a.render, [&] {
    mrf::mesh::write_png(a.render,
                         mrf::mesh::render_labels(input.mesh, mrf::mesh::SiteKind::face, part_labels, picture));
  });
  const double render_s = seconds_since(t);

  written.write(a.report, [&] {
    write_report(a.report, segment_report(a, input, result,
                                          {{"read", read_s},
                                           {"attribute", result.seconds.attribute},
                                           {"graph", result.seconds.graph},
                                           {"label", result.seconds.label},
                                           {"merge", result.seconds.merge},
                                           {"write", write_s},
                                           {"total", seconds_since(start)}},
                                          a.render.empty() ? std::nullopt : std::optional(render_s)));
  });
  written.commit();
  char summary[160];
  std::snprintf(summary, sizeof summary, "done in %.3f s: %zu parts, beta2 %s, energy %.6g", seconds_since(start),
                result.count(), mrf::format_number(result.labelling.model.beta2, 4).c_str(),
                result.labelling.final_energy);
  progress.line(summary);
  bool any = false;
  for (const std::string& p : outputs)
    if (!p.empty()) progress.line("wrote " + (p == "-" ? std::string("standard output") : p)), any = true;
  if (!any) progress.line("no output requested");
  return 0;
}

}  // namespace

void resolve_segment_options(SegmentArgs& a) {
  a.options.weights = parse_weights(a.weights, true);
  a.options.parts = parse_parts(a.parts);
  a.options.label.seed = a.seed;
  a.options.label.optimizer.schedule.threads = a.threads;
}

nlohmann::json segment_report(const SegmentArgs& a, const mrf::mesh::MeshInput& input,
                              const mrf::mesh::SegmentResult& result, const std::map<std::string, double>& seconds,
                              std::optional<double> render_s) {
  mrf::LabelOptions used = a.options.label;
  used.labels = result.labels;
  ReportInput r;
  r.input_path = input.path;
  r.sites = input.mesh.number_of_faces();
  r.site_kind = "face";
  r.attribute = a.options.attribute;
  r.attribute_dimension = result.labelling.model.gaussians.empty()
                              ? 0
                              : static_cast<long>(result.labelling.model.gaussians.front().mean.size());
  r.seed = a.seed;
  r.options = &used;
  r.result = &result.labelling;
  r.warnings = input.warnings;
  r.clique_weights = weights_json(a.options.weights, result.weights);
  for (const mrf::mesh::SkippedFace& f : input.skipped_faces) r.skipped_faces.push_back(f.index);
  r.seconds = seconds;
  if (render_s) r.seconds["render"] = *render_s;
  nlohmann::json report = make_report(r);
  report["segments"] = {{"count", result.count()},
                        {"sizes", result.sizes},
                        {"regions_before_merge", result.regions},
                        {"parts", a.parts},
                        {"min_part", a.options.min_part},
                        {"boundary_price", a.options.boundary_price},
                        {"concave_angle", a.options.concave_angle},
                        {"smooth_boundary", a.options.smooth_boundary},
                        {"log_normalisation", a.options.log_normalisation}};
  return report;
}

void add_segment_options(CLI::App* cmd, SegmentArgs& a) {
  cmd->add_option("-o", a.segments,
                  "Write the part of each face, one id 0..P-1 per line, every input face in file order (-1 for a "
                  "face skipped on reading): the .seg format of the Princeton Segmentation Benchmark");
  cmd->add_option("--out", a.out,
                  "Write the mesh coloured by part (.ply with a 'label' property per face, .off or .obj colours "
                  "only)");
  cmd->add_option("--render", a.render, "Write a PNG of the parts (size, view and up from --render-size, "
                                            "--render-view, --render-up)");
  add_picture_options(cmd, a.picture, "render-", false);
  cmd->add_option("--report", a.report, "Write a JSON report (the parts and their sizes, the model, timings)");
  cmd->add_option("--parts", a.parts,
                  "Parts wanted: an integer N (merging stops at N; fewer only if the labelling has fewer regions, or "
                  "absorbing the small ones leaves fewer), "
                  "or auto: merging stops when no merge lowers the energy")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& v) {
            try {
              parse_parts(v);
            } catch (const mrf::Error& e) {
              return std::string(e.what()).substr(9);  // "--parts: "
            }
            return std::string();
          },
          "N|auto"));
  cmd->add_option("-k", a.options.labels, "Clusters C of the labelling the regions come from")
      ->capture_default_str()
      ->check(integer_in(1, 255));
  cmd->add_option("-a,--attribute", a.options.attribute,
                  "Face attribute: sdf (log-normalised), area, vertex:SPEC, ply:NAME or a file, as for label "
                  "--sites face")
      ->capture_default_str();
  add_weights_option(cmd, a.weights, true);
  cmd->add_option("--min-part", a.options.min_part,
                  "Regions of fewer faces than this fraction of the mesh are absorbed before any other merge")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.999999));
  cmd->add_option("--boundary-price", a.options.boundary_price,
                  "Price of a boundary as long as the square root of the mesh's area, against the observations' "
                  "squared deviation per face (larger: fewer parts with --parts auto)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e300));
  cmd->add_option("--smooth-boundary", a.options.smooth_boundary,
                  "After the energy merge, parts whose common boundary has a mean crease term above this "
                  "(it follows no concave crease and no sharp edge) are merged; 1 = never")
      ->capture_default_str()
      ->check(CLI::Range(1e-300, 1.0));
  cmd->add_option("--seed", a.seed, "Random seed (k-means); same seed, same output")
      ->capture_default_str()
      ->check(integer_in(0, UINT64_MAX));
  add_threads_and_quiet(cmd, a.threads, a.quiet);
}

std::function<int()> add_segment_command(CLI::App& app) {
  auto args = std::make_shared<SegmentArgs>();
  CLI::App* cmd = app.add_subcommand(
      "segment", "Cut MESH into parts as people draw them: faces labelled by their shape diameter function, "
                 "connected regions, merged by energy (docs/cli.md)");
  cmd->add_option("mesh", args->mesh, "Input triangle mesh (.off, .ply, .obj, .stl)")->required();
  add_segment_options(cmd, *args);
  return [args, cmd] {
    require_picture(cmd, "render-", args->render);
    return run_segment(*args);
  };
}

}  // namespace meshmrf_cli
