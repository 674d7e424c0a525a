// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// --weights: the clique weights of a labelling command (uniform, dihedral,
// contrast or a clique weight file), and their summary for the report.

#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <mrf/mesh/clique_weights.hpp>

namespace meshmrf_cli {

/// Registers --weights on a subcommand; `mesh`: the dihedral scheme is offered.
void add_weights_option(CLI::App* cmd, std::string& weights, bool mesh);

/// The scheme of a --weights value: a name of weight_scheme_names (dihedral
/// only where `mesh`), else the path of a clique weight file.
/// \throws mrf::Error for dihedral without a mesh, or a path that is not an existing file
mrf::mesh::CliqueWeightOptions parse_weights(const std::string& spec, bool mesh);

/// The weights of a graph that is not a mesh's (meshmrf graph, image): uniform,
/// contrast (mrf::contrast_weights) or a file (mrf::read_clique_weights).
mrf::mesh::CliqueWeightResult graph_weights(const mrf::mesh::CliqueWeightOptions& options, const mrf::SiteGraph& graph,
                                            const Eigen::MatrixXd& observations);

/// The report's "clique_weights" object (scheme, file or σ, min, median and
/// max over all cliques), or null for uniform weights.
nlohmann::json weights_json(const mrf::mesh::CliqueWeightOptions& options,
                            const mrf::mesh::CliqueWeightResult& weights);

/// One progress line: "clique weights SCHEME: min …, median …, max …".
std::string weights_line(const mrf::mesh::CliqueWeightOptions& options, const mrf::mesh::CliqueWeightResult& weights);

}  // namespace meshmrf_cli
