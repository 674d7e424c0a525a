// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// One labelling of a mesh as `meshmrf label` runs it, shared with the Python
// module: the options of a run, and its steps from the mesh to the report.

#include <cstddef>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <mrf/mesh/attribute_spec.hpp>
#include <mrf/mesh/clique_weights.hpp>
#include <mrf/mesh/element_sites.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/regions.hpp>

#include "common.hpp"
#include "render_options.hpp"
#include "report.hpp"

namespace meshmrf_cli {

struct LabelArgs {
  ModelArgs model;
  std::vector<std::string> inputs;  // meshes or folders, as given
  std::string output_dir;
  unsigned jobs = 1;
  std::string mesh;  // the one mesh of a run
  std::string sites = "vertex";
  std::string attribute;  // empty: the kind's default
  std::string weights = "uniform";  // --weights: a scheme or a clique weight file
  std::string out, regions, render;
  std::string render_confidence;  // --render-confidence: a PNG coloured by each site's confidence
  PictureArgs picture;       // --render-size, --render-view, --render-up
  bool render_each = false;  // batch mode: NAME.png for each mesh
  std::string out_format;  // empty: from the extension of out
  std::size_t min_region = 0;
  bool ascii = false;
  bool batch = false;  // one mesh of a batch: its warnings and errors name it
  CLI::Option* jobs_option = nullptr;
};

/// Registers the options of one mesh's run (all but the meshes, --output-dir
/// and --jobs): sites, attribute, weights, outputs and the model options.
void add_mesh_label_options(CLI::App* cmd, LabelArgs& a);

/// The attribute spec of a run: --attribute, else the default of its site kind.
std::string attribute_spec(const LabelArgs& a);

/// The site graph of input for --sites, checked (sites exist; --beta and
/// --beta2 weigh cliques it has).
mrf::SiteGraph mesh_site_graph(const LabelArgs& a, const mrf::mesh::MeshInput& input);

/// What one labelling of a mesh gives, besides the input.
struct LabelledMesh {
  mrf::SiteGraph graph;  // weighted by --weights
  Labelling run;
  mrf::Regions regions;  // empty unless asked for
  nlohmann::json regions_json, clique_weights;
  std::string attribute;
  long attribute_dimension = 0;
  mrf::mesh::AttributeReport attribute_report;  // spec empty unless geometric
  double attribute_seconds = 0.0;
};

/// The steps of `meshmrf label` after reading: the attribute (or `given`,
/// #sites by d observations in site order), the clique weights, the labelling
/// (run_labelling) and, when `regions`, its regions with --min-region applied
/// to the labels.
/// \throws mrf::Error as meshmrf label reports it
LabelledMesh label_mesh(const LabelArgs& a, const mrf::LabelOptions& options, const mrf::mesh::MeshInput& input,
                        mrf::SiteGraph graph, Progress& progress, bool regions, const Eigen::MatrixXd* given = nullptr);

/// The report's input of a run: everything but its seconds.
ReportInput mesh_report_input(const LabelArgs& a, const mrf::mesh::MeshInput& input, const LabelledMesh& m);

}  // namespace meshmrf_cli
