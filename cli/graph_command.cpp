// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmrf graph` and `meshmrf image`: the same label pipeline on a graph read
// from text files, and on the 4-neighbour grid of a grey-level image.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include <mrf/clique_file.hpp>
#include <mrf/error.hpp>
#include <mrf/grid_graph.hpp>
#include <mrf/label.hpp>
#include <mrf/mesh/render.hpp>
#include <mrf/pgm.hpp>
#include <mrf/text_io.hpp>

#include "commands.hpp"
#include "common.hpp"
#include "report.hpp"
#include "weights.hpp"

namespace meshmrf_cli {
namespace {

struct GraphArgs {
  ModelArgs model;
  std::string weights = "uniform";
  std::size_t sites = 0;
  std::string cliques, observations;
};

struct ImageArgs {
  ModelArgs model;
  std::string weights = "uniform";
  std::string input, out;
};

// A grey image as RGB (r = g = b), for mrf::mesh::write_png; pixels of at most 255.
mrf::mesh::Image grey_to_rgb(const mrf::GreyImage& grey) {
  mrf::mesh::Image rgb{static_cast<int>(grey.width), static_cast<int>(grey.height), {}};
  rgb.rgb.reserve(grey.pixels.size() * 3);
  for (std::uint16_t v : grey.pixels) rgb.rgb.insert(rgb.rgb.end(), 3, static_cast<std::uint8_t>(v));
  return rgb;
}

// Weighs the graph's cliques by --weights (uniform: unchanged); the report's entry.
nlohmann::json apply_weights(const mrf::mesh::CliqueWeightOptions& options, mrf::SiteGraph& graph,
                             const Eigen::MatrixXd& y, Progress& progress) {
  if (options.scheme == mrf::mesh::WeightScheme::uniform) return nullptr;
  if (graph.weighted())
    throw mrf::Error("--weights: the clique file already gives the cliques' weights; drop one of the two");
  const mrf::mesh::CliqueWeightResult w = graph_weights(options, graph, y);
  progress.line(weights_line(options, w));
  graph = graph.with_weights(w.weights.pairs, w.weights.triples);
  return weights_json(options, w);
}

// Runs the pipeline and writes labels and report; `extra` writes the
// command's own outputs first.
int label_and_report(const ModelArgs& m, const mrf::SiteGraph& graph, const Eigen::MatrixXd& y,
                     const nlohmann::json& clique_weights,
                     const std::string& input, const std::string& attribute, const std::string& site_kind,
                     std::chrono::steady_clock::time_point start, double read_s, Progress& progress,
                     const std::vector<std::string>& outputs,
                     const std::function<void(const mrf::LabelResult&, OutputSet&)>& extra) {
  const Labelling run = run_labelling(m, make_label_options(m, progress), graph, y, progress);
  const mrf::LabelOptions& o = run.options;
  const mrf::LabelResult& result = run.result;
  const auto t = std::chrono::steady_clock::now();
  OutputSet written;
  extra(result, written);
  written.write(m.labels_file, [&] { mrf::write_labels_file(m.labels_file, result.labels); });
  written.write(m.confidence_file, [&] { write_confidence_file(m.confidence_file, result.confidence); });
  const double write_s = seconds_since(t);
  written.write(m.report, [&] {
    ReportInput r;
    r.input_path = input;
    r.sites = graph.size();
    r.site_kind = site_kind;
    r.attribute = attribute;
    r.attribute_dimension = static_cast<long>(y.cols());
    r.seed = m.seed;
    r.preset = m.preset;
    r.options = &o;
    r.result = &result;
    r.selection = run.selection ? &*run.selection : nullptr;
    r.selection_options = run.selection_options ? &*run.selection_options : nullptr;
    r.clique_weights = clique_weights;
    r.seconds = {{"read", read_s}, {"attribute", 0.0}, {"write", write_s}, {"total", seconds_since(start)}};
    write_report(m.report, make_report(r));
  });
  written.commit();
  print_summary(progress, result, graph, seconds_since(start), outputs);
  return 0;
}

int run_graph(const GraphArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  Progress progress(a.model.quiet);
  const std::vector<std::string> outputs = {a.model.labels_file, a.model.report, a.model.confidence_file};
  const mrf::mesh::CliqueWeightOptions weight_options = parse_weights(a.weights, false);
  check_outputs(outputs, {a.cliques, a.observations, weight_options.file});
  progress.line("reading " + a.cliques);
  mrf::SiteGraph graph = mrf::read_clique_file(a.cliques, a.sites);
  const Eigen::MatrixXd y = mrf::read_matrix_file(a.observations, a.sites, "site");
  const double read_s = seconds_since(start);
  progress.line(std::to_string(graph.size()) + " sites, " + std::to_string(graph.pairs().size()) + " pairs, " +
                std::to_string(graph.triples().size()) + " triples");
  const nlohmann::json weights = apply_weights(weight_options, graph, y, progress);
  return label_and_report(a.model, graph, y, weights, a.cliques, a.observations, "graph", start, read_s, progress, outputs,
                          [](const mrf::LabelResult&, OutputSet&) {});
}

int run_image(const ImageArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  Progress progress(a.model.quiet);
  const std::vector<std::string> outputs = {a.out, a.model.labels_file, a.model.report, a.model.confidence_file};
  const mrf::mesh::CliqueWeightOptions weight_options = parse_weights(a.weights, false);
  check_outputs(outputs, {a.input, weight_options.file});
  const std::optional<PictureFormat> format =
      a.out.empty() ? std::nullopt
                    : std::optional(picture_format("-o", a.out, {PictureFormat::pgm, PictureFormat::png}));
  progress.line("reading " + a.input);
  const mrf::GreyImage img = mrf::read_pgm(a.input);
  if (format == PictureFormat::png && std::max(img.width, img.height) > 16384)
    throw mrf::Error("-o " + a.out + ": a PNG is at most 16384 pixels a side, " + a.input + " is " +
                     std::to_string(img.width) + "x" + std::to_string(img.height) + " (write .pgm)");
  mrf::SiteGraph graph = mrf::grid_site_graph(img.width, img.height);
  Eigen::MatrixXd y(static_cast<Eigen::Index>(img.pixels.size()), 1);
  for (std::size_t i = 0; i < img.pixels.size(); ++i) y(static_cast<Eigen::Index>(i), 0) = img.pixels[i];
  const double read_s = seconds_since(start);
  progress.line(std::to_string(img.width) + " x " + std::to_string(img.height) + " pixels");
  const nlohmann::json weights = apply_weights(weight_options, graph, y, progress);
  return label_and_report(a.model, graph, y, weights, a.input, "grey level", "pixel", start, read_s, progress, outputs,
                          [&](const mrf::LabelResult& r, OutputSet& written) {
                            written.write(a.out, [&] {
                              // Label l is drawn as grey l·255/(C−1): label order is mean order.
                              mrf::GreyImage out{img.width, img.height, 255, {}};
                              out.pixels.resize(r.labels.size());
                              const int C = r.model.labels();
                              for (std::size_t i = 0; i < r.labels.size(); ++i)
                                out.pixels[i] = static_cast<std::uint16_t>(
                                    C > 1 ? std::lround(255.0 * r.labels[i] / (C - 1)) : 0);
                              if (format == PictureFormat::pgm) mrf::write_pgm(a.out, out);
                              else mrf::mesh::write_png(a.out, grey_to_rgb(out));
                            });
                          });
}

}  // namespace

std::function<int()> add_graph_command(CLI::App& app) {
  auto args = std::make_shared<GraphArgs>();
  CLI::App* cmd = app.add_subcommand("graph", "Label the sites of any graph given by its cliques and observations");
  cmd->add_option("--sites", args->sites, "Number of sites N")->required()->check(integer_in(1, 1 << 30));
  cmd->add_option("--cliques", args->cliques, "Clique file: one clique per line, 2 or 3 site indices in [0, N)")
      ->required();
  cmd->add_option("--observations", args->observations, "Observations: N rows of d numbers")->required();
  add_weights_option(cmd, args->weights, false);
  add_model_options(cmd, args->model, "sites", "site order");
  return [args] { return run_graph(*args); };
}

std::function<int()> add_image_command(CLI::App& app) {
  auto args = std::make_shared<ImageArgs>();
  CLI::App* cmd =
      app.add_subcommand("image", "Segment a grey-level PGM image on its 4-neighbour grid (2-site cliques)");
  cmd->add_option("input", args->input, "Input PGM (P2 or P5)")->required();
  cmd->add_option("-o,--out", args->out,
                  "Write the labels as a picture, label l drawn as grey 255 l / (C - 1): PGM (.pgm, or - for "
                  "standard output) or PNG (.png)");
  add_weights_option(cmd, args->weights, false);
  add_model_options(cmd, args->model, "pixels", "pixel order (row by row from the top left)");
  return [args] { return run_image(*args); };
}

}  // namespace meshmrf_cli
