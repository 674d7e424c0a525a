// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The JSON report shared by every labelling command (keys documented in docs/cli.md).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <mrf/label.hpp>
#include <mrf/select_labels.hpp>

namespace meshmrf_cli {

struct ReportInput {
  std::string input_path;  // mesh or graph file
  std::size_t sites = 0;
  std::string site_kind;  // "vertex", ...
  std::string attribute;  // attribute spec as given
  long attribute_dimension = 0;
  nlohmann::json attribute_settings;
  nlohmann::json regions;                 // region growing summary (else null)      // geometric attributes: the settings used (else null)
  std::uint64_t seed = 0;
  std::string preset = "default";
  const mrf::LabelOptions* options = nullptr;
  const mrf::LabelResult* result = nullptr;
  // -k auto: the scores of every C tried (else both null).
  const mrf::SelectLabelsResult* selection = nullptr;
  const mrf::SelectLabelsOptions* selection_options = nullptr;
  nlohmann::json clique_weights;          // --weights other than uniform: scheme and summary (else null)
  std::vector<std::string> warnings;      // reading and attribute warnings
  std::vector<std::size_t> skipped_faces;  // input faces without a site, file order
  std::vector<std::size_t> skipped_edges;  // input edges without a site (mrf::mesh::input_sites order)
  std::map<std::string, double> seconds;  // read, attribute, write, total (stages come from result)
};

/// Builds the report object.
nlohmann::json make_report(const ReportInput& in);

/// Writes the report atomically, pretty-printed.
void write_report(const std::string& path, const nlohmann::json& report);

}  // namespace meshmrf_cli
