// SPDX-License-Identifier: GPL-3.0-or-later
// meshmrf.segment: `meshmrf segment` on arrays, with the tool's options and report.

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/mesh/element_sites.hpp>
#include <mrf/mesh/segment.hpp>

#include "bindings.hpp"
#include "common.hpp"
#include "segment_args.hpp"

namespace meshmrf_py {
namespace {

using meshmrf_cli::seconds_since;

py::tuple segment(const py::handle& V, const py::handle& F, const py::object& progress, const py::kwargs& options) {
  const auto start = std::chrono::steady_clock::now();
  meshmrf_cli::SegmentArgs a;
  CLI::App cmd("meshmrf.segment");
  meshmrf_cli::add_segment_options(&cmd, a);
  std::vector<std::string> args;
  // -k has a one-letter name: the module spells it k too.
  py::kwargs rest;
  for (const auto& [key, value] : options) {
    if (key.cast<std::string>() == "k") {
      if (!value.is_none()) args.insert(args.end(), {"-k", option_text(value)});
    } else {
      rest[key] = value;
    }
  }
  append_options(args, rest, cmd, {"out", "render", "render_size", "render_view", "render_up", "report", "quiet"});
  parse_options(cmd, args);
  a.mesh = "mesh";
  const MeshArrays arrays = mesh_arrays(V, F);
  meshmrf_cli::Progress hook = python_progress(progress);
  nlohmann::json report;
  std::vector<std::int32_t> segments;
  std::vector<mrf::SiteIndex> sites;
  std::vector<std::size_t> sizes;
  {
    py::gil_scoped_release release;
    meshmrf_cli::resolve_segment_options(a);
    a.options.label.on_stage = [&hook](std::string_view s) { hook.stage(std::string(s)); };
    // Sweeps too, for Ctrl-C within the labelling (the tool shows none).
    a.options.label.optimizer.schedule.on_sweep = [&hook](const mrf::SweepInfo& i) {
      hook.sweep(i.sweep, i.sweeps, i.temperature, i.energy);
      return true;
    };
    const auto t = std::chrono::steady_clock::now();
    const mrf::mesh::MeshInput input = arrays.build(a.mesh);
    if (input.mesh.number_of_faces() == 0) throw mrf::Error(a.mesh + ": no faces to segment");
    const double read_s = seconds_since(t);
    const mrf::mesh::SegmentResult result = mrf::mesh::segment(input, a.options);
    sites = mrf::mesh::input_sites(input, mrf::mesh::SiteKind::face);
    segments.reserve(sites.size());
    for (const mrf::SiteIndex s : sites)
      segments.push_back(s == mrf::mesh::no_site ? -1 : static_cast<std::int32_t>(result.segments[s]));
    sizes = result.sizes;
    report = meshmrf_cli::segment_report(a, input, result,
                                         {{"read", read_s},
                                          {"attribute", result.seconds.attribute},
                                          {"graph", result.seconds.graph},
                                          {"label", result.seconds.label},
                                          {"merge", result.seconds.merge},
                                          {"write", 0.0},
                                          {"total", seconds_since(start)}},
                                         std::nullopt);
  }
  return py::make_tuple(to_array<std::int32_t>(segments), to_array<std::int64_t>(sizes), to_python(report));
}

}  // namespace

void add_segment_function(py::module_& m) {
  m.def("segment", &segment, py::arg("V"), py::arg("F"), py::kw_only(), py::arg("progress") = py::none(),
        R"(Cuts a triangle mesh into parts as meshmrf segment does.

V: #V by 3 vertex positions; F: #F by 3 vertex indices.
options: meshmrf segment's options in snake_case: parts (an int or "auto"),
k (clusters of the labelling), attribute ("sdf", "area", "vertex:SPEC"),
weights, min_part, boundary_price, smooth_boundary, seed, threads.
progress: as for label (called once per stage).
Returns (segments, sizes, report): segments the #F int32 part ids 0..P-1 in
face order (-1 for a face the mesh could not hold), sizes the P int64 face
counts, report the dict of meshmrf segment's JSON report.)");
}

}  // namespace meshmrf_py
