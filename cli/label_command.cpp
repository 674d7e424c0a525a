// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmrf label`: read a mesh and an attribute, run Algorithm 1, write outputs.

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <thread>
#include <ostream>
#include <string>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/format.hpp>
#include <mrf/label.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/render.hpp>
#include <mrf/mesh/vertex_attribute.hpp>
#include <mrf/mesh/element_attribute.hpp>
#include <mrf/mesh/element_sites.hpp>
#include <mrf/mesh/clique_weights.hpp>
#include <mrf/mesh/write_labelled_elements.hpp>
#include <mrf/regions.hpp>
#include <mrf/text_io.hpp>

#include "attribute_json.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "label_mesh.hpp"
#include "render_options.hpp"
#include "report.hpp"
#include "weights.hpp"

namespace meshmrf_cli {
namespace {

// Default attribute of each site kind: cheap and always defined.
std::string default_attribute(mrf::mesh::SiteKind kind) {
  switch (kind) {
    case mrf::mesh::SiteKind::vertex: return "mean-curvature";
    case mrf::mesh::SiteKind::face: return "vertex:mean-curvature";
    case mrf::mesh::SiteKind::edge: return "dihedral";
  }
  return "mean-curvature";
}

// The format of -o: --out-format, else the extension, else (`-`, a pipe or
// any name without an extension) PLY; another extension is refused before any work.
mrf::mesh::MeshFormat out_format(const LabelArgs& a) {
  if (!a.out_format.empty()) return mrf::mesh::parse_mesh_format(a.out_format);
  if (const auto f = mrf::mesh::mesh_format_of(a.out)) return *f;
  if (a.out == "-" || std::filesystem::path(a.out).extension().empty()) return mrf::mesh::MeshFormat::ply;
  const std::vector<std::string> names = mrf::enum_names(mrf::mesh::mesh_format_names);
  throw mrf::Error("-o " + a.out + ": not a mesh format meshmrf writes (." + mrf::join(names, ", .") +
                   "; or --out-format " + mrf::join(names, "|") + ")");
}

// Region sizes binned by powers of two: [1], [2, 3], [4, 7], ...
nlohmann::json size_histogram(const std::vector<std::size_t>& sizes) {
  std::vector<std::size_t> bins;
  for (std::size_t s : sizes) {
    std::size_t b = 0;
    while ((std::size_t{2} << b) <= s) ++b;
    if (bins.size() <= b) bins.resize(b + 1, 0);
    ++bins[b];
  }
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t b = 0; b < bins.size(); ++b)
    out.push_back({{"min", std::size_t{1} << b}, {"max", (std::size_t{2} << b) - 1}, {"count", bins[b]}});
  return out;
}

int run_label(const LabelArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  Progress progress(a.model.quiet, a.batch ? a.mesh + ": " : std::string());
  const std::string attribute = attribute_spec(a);
  const std::vector<std::string> outputs = {a.out,    a.model.labels_file, a.regions,
                                            a.render, a.model.report,      a.model.confidence_file,
                                            a.render_confidence};
  const mrf::mesh::MeshFormat format = a.out.empty() ? mrf::mesh::MeshFormat::ply : out_format(a);
  const mrf::mesh::CliqueWeightOptions weight_options = parse_weights(a.weights, true);
  check_outputs(outputs, {a.mesh, attribute, weight_options.file});
  if (!a.render.empty()) picture_format("--render", a.render, {PictureFormat::png});
  if (!a.render_confidence.empty()) picture_format("--render-confidence", a.render_confidence, {PictureFormat::png});
  const mrf::mesh::RenderOptions picture = render_options(a.picture, "render-");
  const mrf::mesh::SiteKind kind = mrf::mesh::parse_site_kind(a.sites);
  if (!a.render_confidence.empty() && kind == mrf::mesh::SiteKind::edge)
    throw mrf::Error("--render-confidence draws vertex or face sites; edge sites have no confidence picture");
  ModelArgs model = a.model;
  model.sample_confidence = !a.render_confidence.empty();  // the marginals are sampled for it, as for --confidence
  const mrf::LabelOptions o = make_label_options(model, progress);

  auto t = std::chrono::steady_clock::now();
  progress.line("reading " + a.mesh);
  const mrf::mesh::MeshInput input = mrf::mesh::read_mesh(a.mesh);
  mrf::SiteGraph graph = mesh_site_graph(a, input);
  if ((!a.render.empty() || !a.render_confidence.empty()) && input.mesh.number_of_faces() == 0)
    throw mrf::Error(a.mesh + ": no faces to draw for " + (a.render.empty() ? "--render-confidence" : "--render"));
  const double read_s = seconds_since(t);
  progress.line(std::to_string(input.mesh.number_of_vertices()) + " vertices, " +
                std::to_string(input.mesh.number_of_faces()) + " faces; " + std::to_string(graph.size()) + " " +
                a.sites + " sites, " + std::to_string(graph.triples().size()) + " 3-site and " +
                std::to_string(graph.pairs().size()) + " 2-site cliques");
  for (const std::string& w : input.warnings) progress.warning(w);

  LabelledMesh m = label_mesh(a, o, input, std::move(graph), progress,
                              !a.regions.empty() || a.min_region > 1 || !a.model.report.empty());
  const mrf::LabelResult& result = m.run.result;

  t = std::chrono::steady_clock::now();
  // Faces and edges that the reader skipped have no site; the per-element
  // outputs keep a line for them (-1), so that line j is input element j.
  const std::vector<mrf::SiteIndex> sites = mrf::mesh::input_sites(input, kind);
  OutputSet written;
  written.write(a.out, [&] {
    mrf::mesh::write_labelled_mesh(a.out, input, kind, result.labels, format, !a.ascii, result.confidence,
                                   a.model.threads);
  });
  written.write(a.model.labels_file, [&] { write_per_input_element(a.model.labels_file, sites, result.labels); });
  written.write(a.model.confidence_file,
                [&] { write_confidence_per_input_element(a.model.confidence_file, sites, result.confidence); });
  written.write(a.regions, [&] { write_per_input_element(a.regions, sites, m.regions.region); });
  const double write_s = seconds_since(t);
  t = std::chrono::steady_clock::now();
  written.write(a.render,
                [&] { mrf::mesh::write_png(a.render, mrf::mesh::render_labels(input.mesh, kind, result.labels, picture)); });
  written.write(a.render_confidence, [&] {
    mrf::mesh::write_png(a.render_confidence,
                         mrf::mesh::render_confidence(input.mesh, kind, result.confidence, result.labels, picture));
  });
  const double render_s = seconds_since(t);

  if (!a.model.report.empty()) {
    ReportInput r = mesh_report_input(a, input, m);
    // "total" is read to render; the report's own writing is not in it.
    r.seconds = {{"read", read_s}, {"attribute", m.attribute_seconds}, {"write", write_s}, {"total", seconds_since(start)}};
    if (!a.render.empty() || !a.render_confidence.empty()) r.seconds["render"] = render_s;
    write_report(a.model.report, make_report(r));
    written.add(a.model.report);
  }
  written.commit();
  print_summary(progress, result, m.graph, seconds_since(start), outputs);
  return 0;
}

// Batch mode: the inputs, folders replaced by the mesh files they contain
// (sorted by name, not recursive).
std::vector<std::string> expand_inputs(const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::vector<std::string> meshes;
  for (const std::string& in : inputs) {
    std::error_code ec;
    if (!fs::is_directory(in, ec)) {
      meshes.push_back(in);
      continue;
    }
    std::vector<std::string> found;
    for (const fs::directory_entry& e : fs::directory_iterator(in, ec)) {
      const std::string ext = mrf::lowercase_extension(e.path().string());
      if (e.is_regular_file(ec) && (ext == ".off" || ext == ".ply" || ext == ".obj" || ext == ".stl"))
        found.push_back(e.path().string());
    }
    if (ec) throw mrf::Error(in + ": cannot list the folder: " + ec.message());
    if (found.empty()) throw mrf::Error(in + ": no mesh files (.off, .ply, .obj, .stl) in the folder");
    std::sort(found.begin(), found.end());
    meshes.insert(meshes.end(), found.begin(), found.end());
  }
  return meshes;
}

// `meshmrf label A B ... --output-dir DIR [--jobs N]`: each mesh labelled as
// by a single run, its outputs named after it in DIR; a failing mesh is
// reported and skipped (its outputs removed), the others go on.
int run_batch(const LabelArgs& a) {
  namespace fs = std::filesystem;
  if (a.output_dir.empty())
    throw mrf::Error("several meshes (or a folder) need --output-dir, where each mesh's outputs are written");
  if (!a.out.empty() || !a.model.labels_file.empty() || !a.regions.empty() || !a.render.empty() ||
      !a.render_confidence.empty() || !a.model.report.empty())
    throw mrf::Error("with --output-dir the outputs are named after each mesh: drop -o, --labels, --regions, "
                     "--render, --render-confidence and --report");
  if (!a.model.confidence_file.empty())
    throw mrf::Error("with --output-dir the outputs are named after each mesh: drop --confidence (each NAME.ply has "
                     "the confidence as its quality property with --decision mpm)");
  if (a.jobs < 1) throw mrf::Error("--jobs must be at least 1");
  if (parse_weights(a.weights, true).scheme == mrf::mesh::WeightScheme::file)
    throw mrf::Error("--weights " + a.weights + ": a clique weight file is for one mesh (its cliques), not a batch");
  const std::vector<std::string> meshes = expand_inputs(a.inputs);
  std::map<std::string, std::string> stems;  // stem -> mesh: two meshes must not write the same files
  for (const std::string& m : meshes) {
    const std::string stem = fs::path(m).stem().string();
    if (auto [it, fresh] = stems.emplace(stem, m); !fresh)
      throw mrf::Error(m + " and " + it->second + " would both write " + stem + ".* in " + a.output_dir);
  }
  std::error_code ec;
  fs::create_directories(a.output_dir, ec);
  if (ec || !fs::is_directory(a.output_dir))
    throw mrf::Error(a.output_dir + ": cannot create the output folder" + (ec ? ": " + ec.message() : std::string()));

  std::mutex mutex;  // guards the messages and the failure list
  std::vector<std::string> failed;
  std::size_t done = 0;
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < meshes.size();) {
      LabelArgs b = a;
      b.mesh = meshes[i];
      const std::string base = (fs::path(a.output_dir) / fs::path(b.mesh).stem()).string();
      b.out = base + "." + (a.out_format.empty() ? std::string("ply") : a.out_format);
      b.model.labels_file = base + ".labels.txt";
      b.regions = base + ".regions.txt";
      b.model.report = base + ".json";
      if (a.render_each) b.render = base + ".png";
      b.model.quiet = true;
      b.batch = true;
      // Jobs share the cores: "all cores" for each would oversubscribe them.
      if (a.jobs > 1 && b.model.threads == 0) b.model.threads = 1;
      const auto start = std::chrono::steady_clock::now();
      std::string error;
      try {
        run_label(b);
      } catch (const std::bad_alloc&) {
        error = b.mesh + ": out of memory";
      } catch (const std::exception& e) {
        // Every line names the mesh; most messages already start with it.
        error = e.what();
        if (!error.starts_with(b.mesh + ":")) error = b.mesh + ": " + error;
      }
      const std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (!error.empty()) {
        failed.push_back(b.mesh);
        std::fprintf(stderr, "meshmrf: error: %s\n", error.c_str());
      } else if (!a.model.quiet) {
        std::fprintf(stderr, "[%zu/%zu] %s: done in %.3f s\n", done, meshes.size(), b.mesh.c_str(),
                     seconds_since(start));
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (unsigned j = 1; j < std::min<std::size_t>(a.jobs, meshes.size()); ++j) pool.emplace_back(worker);
    worker();
  }
  std::sort(failed.begin(), failed.end());
  std::fprintf(stderr, "meshmrf: labelled %zu of %zu meshes into %s%s%s\n", meshes.size() - failed.size(),
               meshes.size(), a.output_dir.c_str(), failed.empty() ? "" : "; failed: ", mrf::join(failed).c_str());
  return failed.empty() ? 0 : 1;
}

}  // namespace

std::string attribute_spec(const LabelArgs& a) {
  return a.attribute.empty() ? default_attribute(mrf::mesh::parse_site_kind(a.sites)) : a.attribute;
}

mrf::SiteGraph mesh_site_graph(const LabelArgs& a, const mrf::mesh::MeshInput& input) {
  mrf::SiteGraph graph = mrf::mesh::site_graph(input.mesh, mrf::mesh::parse_site_kind(a.sites), a.model.threads);
  if (graph.size() == 0) throw mrf::Error(a.mesh + ": no faces, so no " + a.sites + " sites");
  check_clique_weights(a.model, graph);
  return graph;
}

LabelledMesh label_mesh(const LabelArgs& a, const mrf::LabelOptions& options, const mrf::mesh::MeshInput& input,
                        mrf::SiteGraph graph, Progress& progress, bool want_regions, const Eigen::MatrixXd* given) {
  const mrf::mesh::SiteKind kind = mrf::mesh::parse_site_kind(a.sites);
  LabelledMesh m;
  m.attribute = given ? std::string() : attribute_spec(a);
  auto t = std::chrono::steady_clock::now();
  Eigen::MatrixXd computed;
  if (!given) {
    progress.line("attribute " + m.attribute);
    const mrf::mesh::AttributeOptions attribute_options{
        static_cast<unsigned>(a.model.threads), [&progress](std::string_view s) { progress.line(std::string(s)); }};
    computed = mrf::mesh::element_attribute(input, kind, m.attribute, &m.attribute_report, attribute_options);
  }
  const Eigen::MatrixXd& y = given ? *given : computed;
  m.attribute_seconds = seconds_since(t);
  m.attribute_dimension = static_cast<long>(y.cols());
  for (const std::string& w : m.attribute_report.warnings) progress.warning(w);

  // Clique weights (uniform: the graph as it is, unweighted).
  const mrf::mesh::CliqueWeightOptions weight_options = parse_weights(a.weights, true);
  mrf::mesh::CliqueWeightResult weights = mrf::mesh::clique_weights(input.mesh, kind, graph, y, weight_options);
  if (weight_options.scheme != mrf::mesh::WeightScheme::uniform) {
    progress.line(weights_line(weight_options, weights));
    graph = graph.with_weights(weights.weights.pairs, weights.weights.triples, a.model.threads);
  }
  m.clique_weights = weights_json(weight_options, weights);

  m.run = run_labelling(a.model, options, graph, y, progress);
  mrf::LabelResult& result = m.run.result;

  // Region growing (§7): connected regions of equal label, small ones merged
  // into their largest neighbour; the merged labels are the ones written.
  if (want_regions) {
    m.regions = mrf::find_regions(graph, result.labels);
    const std::size_t before = m.regions.count();
    if (a.min_region > 1) {
      result.labels = mrf::merge_small_regions(graph, std::move(result.labels), a.min_region);
      result.label_counts = mrf::label_counts(result.labels, m.run.options.labels);
      if (!result.confidence.empty()) result.confidence = mrf::label_confidence(result.marginals, result.labels);
      m.regions = mrf::find_regions(graph, result.labels);
    }
    m.regions_json = {{"count", m.regions.count()},
                      {"count_before_merge", before},
                      {"min_region", a.min_region},
                      {"size_histogram", size_histogram(m.regions.sizes)}};
    progress.line(std::to_string(m.regions.count()) + " regions" +
                  (a.min_region > 1 ? " (" + std::to_string(before) + " before merging)" : std::string()));
  }
  m.graph = std::move(graph);
  return m;
}

ReportInput mesh_report_input(const LabelArgs& a, const mrf::mesh::MeshInput& input, const LabelledMesh& m) {
  ReportInput r;
  r.input_path = input.path;
  r.sites = m.graph.size();
  r.site_kind = a.sites;
  r.attribute = m.attribute;
  r.attribute_dimension = m.attribute_dimension;
  r.seed = a.model.seed;
  r.preset = a.model.preset;
  r.options = &m.run.options;
  r.result = &m.run.result;
  r.selection = m.run.selection ? &*m.run.selection : nullptr;
  r.selection_options = m.run.selection_options ? &*m.run.selection_options : nullptr;
  r.warnings = input.warnings;
  r.skipped_faces.reserve(input.skipped_faces.size());
  for (const mrf::mesh::SkippedFace& f : input.skipped_faces) r.skipped_faces.push_back(f.index);
  if (!input.skipped_faces.empty()) {
    const std::vector<mrf::SiteIndex> edges = mrf::mesh::input_sites(input, mrf::mesh::SiteKind::edge);
    for (std::size_t j = 0; j < edges.size(); ++j)
      if (edges[j] == mrf::mesh::no_site) r.skipped_edges.push_back(j);
  }
  r.regions = m.regions_json;
  r.clique_weights = m.clique_weights;
  // A geometric vertex attribute (directly or as vertex:SPEC) reports its settings.
  if (!m.attribute_report.spec.empty()) {
    r.attribute_settings = attribute_settings_json(m.attribute_report);
    r.warnings.insert(r.warnings.end(), m.attribute_report.warnings.begin(), m.attribute_report.warnings.end());
  }
  return r;
}

void add_mesh_label_options(CLI::App* cmd, LabelArgs& a) {
  add_enum_option(cmd, "--sites", a.sites, mrf::mesh::site_kind_names, "Mesh element carrying the labels: ");
  cmd->add_option("-a,--attribute", a.attribute,
                  "Per-vertex attribute: KIND[:MEASURE[:P]] with KIND curvature (normal cycle), curvature-jet or "
                  "roughness, MEASURE max|min|mean|gauss|absmax (none for roughness: roughness::P), P the neighbourhood radius as a fraction of the "
                  "bounding box's largest side (e.g. curvature:max:0.06; no P or 0 = the ring neighbourhood); a text file (one row per "
                  "vertex, d columns); ply:NAME (a vertex property of a PLY mesh); or a built-in: " +
                      mrf::join(mrf::mesh::builtin_vertex_attributes()) +
                  ". Face sites: sdf, sdf-cgal, area, vertex:SPEC (a vertex attribute averaged over the corners), a file or "
                  "ply:NAME (default vertex:mean-curvature); edge sites: dihedral (default), length, vertex:SPEC, "
                  "a file (default for vertices: mean-curvature)");
  add_weights_option(cmd, a.weights, true);
  cmd->add_option("-o,--out", a.out,
                  "Write the mesh coloured by label, every input face in file order; the format from the extension: "
                  ".ply (with a 'label' property per vertex, per face, or for edge sites per vertex by majority of "
                  "its edges plus an edge element), .off or .obj (colours only; see docs/cli.md)");
  cmd->add_option("--out-format", a.out_format, "Format of -o whatever its extension (default: from the extension; PLY for - and names without one)")
      ->check(CLI::IsMember(mrf::enum_names(mrf::mesh::mesh_format_names)));
  cmd->add_option("--render", a.render,
                  "Write a PNG of the labelled mesh as meshmrf render draws it (size, view and up from "
                  "--render-size, --render-view, --render-up)");
  cmd->add_option("--render-confidence", a.render_confidence,
                  "Write a PNG of each site's confidence (the posterior marginal of its label, sampled as for "
                  "--confidence) as meshmrf render --colour confidence draws it, label lines included; vertex or "
                  "face sites");
  cmd->add_flag("--render-each", a.render_each, "Batch mode: also write each mesh's NAME.png (as --render)");
  add_picture_options(cmd, a.picture, "render-", false);
  cmd->add_option("--regions", a.regions,
                  "Write the region of each site (connected sites of equal label), one integer per line");
  cmd->add_option("--min-region", a.min_region,
                  "Merge regions of fewer sites into their largest neighbouring region (changes the labels written)")
      ->capture_default_str()
      ->check(integer_in(0, SIZE_MAX));
  add_model_options(cmd, a.model, "sites",
                    "input order: one line per vertex, face or edge of the file, per --sites (-1 for a face skipped on reading, or an edge of skipped faces only)");
  cmd->add_flag("--ascii", a.ascii, "Write the PLY as ASCII instead of binary");
}

std::function<int()> add_label_command(CLI::App& app) {
  auto args = std::make_shared<LabelArgs>();
  CLI::App* cmd = app.add_subcommand(
      "label", "Label the vertices, edges or faces of MESH into C clusters (Algorithm 1 of the paper)");
  cmd->add_option("mesh", args->inputs,
                  "Input mesh (.off, .ply, .obj, .stl); several meshes or folders (their mesh files) with "
                  "--output-dir")
      ->required();
  cmd->add_option("--output-dir", args->output_dir,
                  "Batch mode: write each mesh's NAME.ply, NAME.labels.txt, NAME.regions.txt and NAME.json here "
                  "(created if missing); a failing mesh is reported and the others go on");
  args->jobs_option = cmd->add_option("--jobs", args->jobs,
                                     "Batch mode (needs --output-dir): meshes labelled at the same time (each on "
                                     "one thread unless --threads is given)")
                          ->capture_default_str()
                          ->check(integer_in(1, 1024));
  add_mesh_label_options(cmd, *args);
  return [args, cmd] {
    const bool batch = !(args->inputs.size() == 1 && args->output_dir.empty());
    if (args->output_dir.empty() && args->jobs_option->count() > 0)
      throw mrf::Error("--jobs needs --output-dir: it sets how many meshes of a batch run at once (one mesh runs "
                       "on --threads)");
    if (args->render_each && !batch)
      throw mrf::Error("--render-each is for batch mode (--output-dir); for one mesh use --render FILE.png");
    if (any_picture_option_given(cmd, "render-") && args->render.empty() && args->render_confidence.empty() &&
        !args->render_each)
      throw mrf::Error(std::string("--render-size, --render-view and --render-up need ") +
                       (batch ? "--render-each" : "--render FILE.png or --render-confidence FILE.png"));
    if (!batch) {
      args->mesh = args->inputs[0];
      return run_label(*args);
    }
    return run_batch(*args);
  };
}

}  // namespace meshmrf_cli
