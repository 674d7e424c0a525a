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
#include <mrf/label.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/render.hpp>
#include <mrf/mesh/vertex_attribute.hpp>
#include <mrf/mesh/element_attribute.hpp>
#include <mrf/mesh/element_sites.hpp>
#include <mrf/mesh/write_labeled_elements.hpp>
#include <mrf/regions.hpp>
#include <mrf/text_io.hpp>

#include "attribute_json.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "report.hpp"

namespace meshmrf_cli {
namespace {

struct LabelArgs {
  ModelArgs model;
  std::vector<std::string> inputs;  // meshes or folders, as given
  std::string output_dir;
  unsigned jobs = 1;
  std::string mesh;  // the one mesh of a run
  std::string sites = "vertex";
  std::string attribute;  // empty: the kind's default
  std::string out, regions, render;
  std::size_t min_region = 0;
  bool ascii = false;
};

// Default attribute of each site kind: cheap and always defined.
std::string default_attribute(mrf::mesh::SiteKind kind) {
  switch (kind) {
    case mrf::mesh::SiteKind::vertex: return "mean-curvature";
    case mrf::mesh::SiteKind::face: return "vertex:mean-curvature";
    case mrf::mesh::SiteKind::edge: return "dihedral";
  }
  return "mean-curvature";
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
  Progress progress(a.model.quiet);
  const mrf::mesh::SiteKind kind = mrf::mesh::parse_site_kind(a.sites);
  const std::string attribute = a.attribute.empty() ? default_attribute(kind) : a.attribute;
  const std::vector<std::string> outputs = {a.out, a.model.labels_file, a.regions, a.render, a.model.report};
  check_outputs(outputs, {a.mesh, attribute});
  if (!a.render.empty()) picture_format("--render", a.render, {"png"});
  mrf::LabelOptions o = make_label_options(a.model, progress);

  auto t = std::chrono::steady_clock::now();
  progress.line("reading " + a.mesh);
  const mrf::mesh::MeshInput input = mrf::mesh::read_mesh(a.mesh);
  const mrf::SiteGraph graph = mrf::mesh::site_graph(input.mesh, kind, a.model.threads);
  if (graph.size() == 0) throw mrf::Error(a.mesh + ": no faces, so no " + a.sites + " sites");
  if (!a.render.empty() && input.mesh.number_of_faces() == 0)
    throw mrf::Error(a.mesh + ": no faces to draw for --render");
  const double read_s = seconds_since(t);
  progress.line(std::to_string(input.mesh.number_of_vertices()) + " vertices, " +
                std::to_string(input.mesh.number_of_faces()) + " faces; " + std::to_string(graph.size()) + " " +
                a.sites + " sites, " + std::to_string(graph.triples().size()) + " 3-site and " +
                std::to_string(graph.pairs().size()) + " 2-site cliques");
  for (const std::string& w : input.warnings) progress.line("warning: " + w);

  t = std::chrono::steady_clock::now();
  progress.line("attribute " + attribute);
  mrf::mesh::AttributeReport attribute_report;
  const bool geometric = kind == mrf::mesh::SiteKind::vertex && mrf::mesh::is_geometric_attribute_spec(attribute);
  const Eigen::MatrixXd y = kind == mrf::mesh::SiteKind::vertex
                                ? mrf::mesh::vertex_attribute(input, attribute, &attribute_report)
                                : mrf::mesh::element_attribute(input, kind, attribute);
  const double attribute_s = seconds_since(t);
  if (geometric)
    for (const std::string& w : attribute_report.warnings) progress.line("warning: " + w);

  Labelling run = run_labelling(a.model, o, graph, y, progress);
  mrf::LabelResult& result = run.result;
  o = run.options;  // labels = the C used

  // Region growing (§7): connected regions of equal label, small ones merged
  // into their largest neighbour; the merged labels are the ones written.
  nlohmann::json regions_json;
  mrf::Regions regions;
  if (!a.regions.empty() || a.min_region > 1 || !a.model.report.empty()) {
    const std::size_t before = mrf::find_regions(graph, result.labels).count();
    if (a.min_region > 1) {
      result.labels = mrf::merge_small_regions(graph, std::move(result.labels), a.min_region);
      result.label_counts = mrf::label_counts(result.labels, o.labels);
    }
    regions = mrf::find_regions(graph, result.labels);
    regions_json = {{"count", regions.count()},
                    {"count_before_merge", before},
                    {"min_region", a.min_region},
                    {"size_histogram", size_histogram(regions.sizes)}};
    progress.line(std::to_string(regions.count()) + " regions" +
                  (a.min_region > 1 ? " (" + std::to_string(before) + " before merging)" : std::string()));
  }

  t = std::chrono::steady_clock::now();
  OutputSet written;
  if (!a.out.empty()) {
    mrf::mesh::write_labeled_mesh(a.out, input.mesh, kind, result.labels, !a.ascii);
    written.add(a.out);
  }
  if (!a.model.labels_file.empty()) {
    mrf::write_labels_file(a.model.labels_file, result.labels);
    written.add(a.model.labels_file);
  }
  if (!a.regions.empty()) {
    mrf::write_file_atomically(
        a.regions,
        [&](std::ostream& os) {
          for (std::uint32_t r : regions.region) os << r << '\n';
        },
        false);
    written.add(a.regions);
  }
  if (!a.render.empty()) {
    mrf::mesh::write_png(a.render, mrf::mesh::render_labels(input.mesh, kind, result.labels, {}));
    written.add(a.render);
  }
  const double write_s = seconds_since(t);

  if (!a.model.report.empty()) {
    ReportInput r;
    r.input_path = a.mesh;
    r.sites = graph.size();
    r.site_kind = a.sites;
    r.attribute = attribute;
    r.attribute_dimension = static_cast<long>(y.cols());
    r.seed = a.model.seed;
    r.preset = a.model.preset;
    r.options = &o;
    r.result = &result;
    r.selection = run.selection ? &*run.selection : nullptr;
    r.selection_options = run.selection_options ? &*run.selection_options : nullptr;
    r.warnings = input.warnings;
    r.regions = regions_json;
    if (geometric) {
      r.attribute_settings = attribute_settings_json(attribute_report);
      r.warnings.insert(r.warnings.end(), attribute_report.warnings.begin(), attribute_report.warnings.end());
    }
    // "total" is read to write; the report's own writing is not in it.
    r.seconds = {{"read", read_s}, {"attribute", attribute_s}, {"write", write_s}, {"total", seconds_since(start)}};
    write_report(a.model.report, make_report(r));
    written.add(a.model.report);
  }
  written.commit();
  print_summary(progress, result, seconds_since(start), outputs);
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
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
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
      !a.model.report.empty())
    throw mrf::Error("with --output-dir the outputs are named after each mesh: drop -o, --labels, --regions, "
                     "--render and --report");
  if (a.jobs < 1) throw mrf::Error("--jobs must be at least 1");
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
      b.out = base + ".ply";
      b.model.labels_file = base + ".labels.txt";
      b.regions = base + ".regions.txt";
      b.model.report = base + ".json";
      b.model.quiet = true;
      // Jobs share the cores: "all cores" for each would oversubscribe them.
      if (a.jobs > 1 && b.model.threads == 0) b.model.threads = 1;
      const auto start = std::chrono::steady_clock::now();
      std::string error;
      try {
        run_label(b);
      } catch (const std::bad_alloc&) {
        error = b.mesh + ": out of memory";
      } catch (const std::exception& e) {
        error = e.what();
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
  std::string list;
  for (const std::string& f : failed) list += (list.empty() ? "" : ", ") + f;
  std::fprintf(stderr, "meshmrf: labelled %zu of %zu meshes into %s%s%s\n", meshes.size() - failed.size(),
               meshes.size(), a.output_dir.c_str(), failed.empty() ? "" : "; failed: ", list.c_str());
  return failed.empty() ? 0 : 1;
}

}  // namespace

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
  cmd->add_option("--jobs", args->jobs, "Batch mode: meshes labelled at the same time (each on one thread unless "
                                        "--threads is given)")
      ->capture_default_str()
      ->check(CLI::Range(1u, 1024u));
  cmd->add_option("--sites", args->sites,
                  "Mesh element carrying the labels: vertex (neighbours along edges, triangles as 3-site cliques), "
                  "edge (edges of a triangle as a 3-site clique; order by (smaller, larger) vertex index) or face "
                  "(faces sharing an edge as 2-site cliques)")
      ->capture_default_str()
      ->check(CLI::IsMember({"vertex", "edge", "face"}));
  std::string builtins;
  for (const std::string& b : mrf::mesh::builtin_vertex_attributes()) builtins += (builtins.empty() ? "" : ", ") + b;
  cmd->add_option("-a,--attribute", args->attribute,
                  "Per-vertex attribute: KIND[:MEASURE[:P]] with KIND curvature (normal cycle), curvature-jet or "
                  "roughness, MEASURE max|min|mean|gauss|absmax, P the neighbourhood radius as a fraction of the "
                  "bounding box's largest side (e.g. curvature:max:0.06; no P = 1-ring); a text file (one row per "
                  "vertex, d columns); ply:NAME (a vertex property of a PLY mesh); or a built-in: " + builtins +
                  ". Face sites: sdf, area, vertex:SPEC (a vertex attribute averaged over the corners), a file or "
                  "ply:NAME (default vertex:mean-curvature); edge sites: dihedral (default), length, vertex:SPEC, "
                  "a file (default for vertices: mean-curvature)");
  cmd->add_option("-o,--out", args->out,
                  "Write a PLY coloured by label with a 'label' property (per vertex, per face, or for edge sites "
                  "per vertex by majority of its edges plus an edge element)");
  cmd->add_option("--render", args->render,
                  "Write a PNG of the labelled mesh (meshmrf render's defaults: 1024x768, iso view)");
  cmd->add_option("--regions", args->regions,
                  "Write the region of each site (connected sites of equal label), one integer per line");
  cmd->add_option("--min-region", args->min_region,
                  "Merge regions of fewer sites into their largest neighbouring region (changes the labels written)")
      ->capture_default_str();
  add_model_options(cmd, args->model, "vertex");
  cmd->add_flag("--ascii", args->ascii, "Write the PLY as ASCII instead of binary");
  return [args] {
    if (args->inputs.size() == 1 && args->output_dir.empty()) {
      args->mesh = args->inputs[0];
      return run_label(*args);
    }
    return run_batch(*args);
  };
}

}  // namespace meshmrf_cli
