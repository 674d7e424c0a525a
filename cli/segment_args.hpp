// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The options of `meshmrf segment` and its report, shared with the Python module.

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <mrf/label.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/segment.hpp>

#include "render_options.hpp"

namespace meshmrf_cli {

struct SegmentArgs {
  std::string mesh, segments, out, render, report;
  std::string parts = "auto";
  std::string weights = "uniform";  // --weights: a scheme or a clique weight file
  mrf::mesh::SegmentOptions options;
  std::uint64_t seed = mrf::LabelOptions{}.seed;
  int threads = mrf::LabelOptions{}.optimizer.schedule.threads;
  PictureArgs picture;
  bool quiet = false;
};

/// Registers every option of `meshmrf segment` but the mesh.
void add_segment_options(CLI::App* cmd, SegmentArgs& a);

/// Puts --weights, --parts, --seed and --threads into a.options.
/// \throws mrf::Error for a --weights that is no scheme and no file
void resolve_segment_options(SegmentArgs& a);

/// The report of a segmentation: meshmrf label's keys for its labelling, and "segments".
nlohmann::json segment_report(const SegmentArgs& a, const mrf::mesh::MeshInput& input,
                              const mrf::mesh::SegmentResult& result, const std::map<std::string, double>& seconds,
                              std::optional<double> render_s);

}  // namespace meshmrf_cli
