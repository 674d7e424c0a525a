// SPDX-License-Identifier: GPL-3.0-or-later
#include "mrf/mesh/attribute_spec.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

#include "mrf/error.hpp"
#include "mrf/format.hpp"
#include "mrf/mesh/jet_curvature.hpp"
#include "mrf/mesh/mesh_scale.hpp"
#include "mrf/mesh/normal_cycle_curvature.hpp"
#include "mrf/mesh/roughness.hpp"
#include "threads.hpp"

namespace mrf::mesh {
namespace {

constexpr double kMaxRadius = 10.0;

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  for (;;) {
    const auto pos = s.find(':');
    out.push_back(s.substr(0, pos));
    if (pos == std::string_view::npos) return out;
    s.remove_prefix(pos + 1);
  }
}

// Sets value to the value named s in table; false if none is.
template <class E, std::size_t N>
bool find_name(const std::array<EnumName<E>, N>& table, std::string_view s, E& value) {
  for (const EnumName<E>& entry : table)
    if (entry.name == s) return value = entry.value, true;
  return false;
}

}  // namespace

bool is_geometric_attribute_spec(const std::string& text) {
  AttributeKind k;
  return find_name(attribute_kind_names, split(text).front(), k);
}

AttributeSpec parse_attribute_spec(const std::string& text) {
  const auto fail = [&](const std::string& what) {
    throw Error("attribute spec \"" + text + "\": " + what);
  };
  const auto fields = split(text);
  if (fields.size() > 3) fail("too many fields (expected KIND[:MEASURE[:RADIUS]])");
  AttributeSpec spec;
  if (!find_name(attribute_kind_names, fields[0], spec.kind))
    fail("unknown kind \"" + std::string(fields[0]) + "\" (expected " + enum_name_list(attribute_kind_names) + ")");
  if (fields.size() > 1 && !fields[1].empty()) {
    if (spec.kind == AttributeKind::roughness)
      fail("roughness takes no measure, got \"" + std::string(fields[1]) + "\" (write roughness::RADIUS)");
    if (!find_name(curvature_measure_names, fields[1], spec.measure))
      fail("unknown measure \"" + std::string(fields[1]) + "\" (expected " + enum_name_list(curvature_measure_names) +
           ")");
  }
  if (fields.size() > 2 && !fields[2].empty()) {
    const std::string_view r = fields[2];
    double value = 0.0;
    const auto [end, ec] = std::from_chars(r.data(), r.data() + r.size(), value);
    if (ec != std::errc() || end != r.data() + r.size() || !std::isfinite(value))
      fail("radius \"" + std::string(r) + "\" is not a number");
    if (value < 0.0) fail("radius " + std::string(r) + " must be >= 0 (0 or none: the ring neighbourhood)");
    if (value > kMaxRadius)
      fail("radius " + std::string(r) + " is absurd: it is a fraction of the bounding box, at most 10");
    spec.radius = value;
  }
  return spec;
}

std::string to_string(const AttributeSpec& spec) {
  std::string s(to_string(spec.kind));
  if (spec.kind != AttributeKind::roughness) s += ":" + std::string(to_string(spec.measure));
  if (spec.radius > 0.0) s += (spec.kind == AttributeKind::roughness ? "::" : ":") + format_number(spec.radius);
  return s;
}

Eigen::VectorXd compute_attribute(const SurfaceMesh& mesh, const AttributeSpec& spec, AttributeReport& out) {
  out = AttributeReport{};
  out.spec = to_string(spec);
  out.kind = std::string(to_string(spec.kind));
  out.radius_fraction = spec.radius;
  out.bbox_max_side = bounding_box_max_side(mesh);
  out.mean_edge_length = mean_edge_length(mesh);
  out.radius = spec.radius * out.bbox_max_side;
  out.threads = static_cast<unsigned>(mrf::detail::worker_count(spec.threads, mesh.number_of_vertices()));
  const bool ball = spec.radius > 0.0;
  const auto stage = [&](const std::string& s) {
    if (spec.on_stage) spec.on_stage(s);
  };
  const std::string where = ball ? "ball r = " + format_number(out.radius, 4) : std::string();
  // The first warning when a ball radius is below 2 mean edge lengths.
  const auto check_radius = [&](const std::string& what, const std::string& effect) {
    if (!ball || out.radius >= 2.0 * out.mean_edge_length) return;
    out.warnings.insert(out.warnings.begin(), what + " r = " + format_number(out.radius, 4) +
                                                  " is below 2 mean edge lengths (" +
                                                  format_number(2.0 * out.mean_edge_length, 4) + "; mean edge length " +
                                                  format_number(out.mean_edge_length, 4) + "): " + effect);
  };

  switch (spec.kind) {
    case AttributeKind::curvature: {
      out.measure = std::string(to_string(spec.measure));
      out.estimator = "normal-cycle curvature tensor (Cohen-Steiner & Morvan 2003)";
      out.neighbourhood = ball ? "ball" : "1-ring";
      stage("normal-cycle curvature, " + (ball ? where : out.neighbourhood));
      CurvatureResult c = normal_cycle_curvature(mesh, {.radius = spec.radius, .threads = spec.threads});
      out.warnings = std::move(c.warnings);
      return c.values(spec.measure);
    }
    case AttributeKind::curvature_jet: {
      out.measure = std::string(to_string(spec.measure));
      out.estimator = "jet fitting, degree 2, Monge form (Cazals & Pouget 2005, CGAL)";
      out.neighbourhood = ball ? "ball" : "2-ring";
      stage("jet-fitting curvature, " + (ball ? where : out.neighbourhood));
      CurvatureResult c = jet_curvature(mesh, {.rings = 2, .radius = spec.radius, .degree = 2, .threads = spec.threads});
      out.warnings = std::move(c.warnings);
      check_radius("jet radius", "the neighbourhood was grown by rings");
      return c.values(spec.measure);
    }
    case AttributeKind::roughness: {
      RoughnessOptions o;
      o.window = spec.radius;
      o.threads = spec.threads;
      if (spec.on_stage) o.on_stage = [&](std::string_view s) { stage("roughness: " + std::string(s)); };
      out.estimator =
          "roughness after Lavoue 2007: window median of the normal displacement under Taubin smoothing, "
          "in mean edge lengths";
      out.neighbourhood = ball ? "ball" : "2-ring";
      out.smoothing_iterations = o.smoothing.iterations;
      out.smoothing_lambda = o.smoothing.lambda;
      out.smoothing_mu = o.smoothing.mu;
      RoughnessResult r = roughness(mesh, o);
      out.warnings = std::move(r.warnings);
      check_radius("roughness window", "the window is about the 1-ring");
      return r.roughness;
    }
  }
  return {};
}

}  // namespace mrf::mesh
