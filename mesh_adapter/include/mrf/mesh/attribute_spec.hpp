// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file attribute_spec.hpp
/// The one entry point from a spec string to a per-vertex geometric attribute
/// (curvature, jet curvature, roughness), for the CLI.
///
/// Spec grammar: KIND[:MEASURE[:RADIUS]], empty fields take the defaults.
///   KIND     curvature      normal-cycle tensor (normal_cycle_curvature.hpp)
///            curvature-jet  jet fitting, degree 2 (jet_curvature.hpp)
///            roughness      Lavoué 2007 roughness (roughness.hpp)
///   MEASURE  max | min | mean | gauss | absmax, default max; must be empty
///            for roughness
///   RADIUS   p, fraction of the largest bounding-box side, 0 <= p <= 10;
///            0 or absent = the ring neighbourhood of the kind: 1-ring tensor
///            for curvature, 2-ring for curvature-jet, 2-ring window for
///            roughness
/// Examples: "curvature" (= curvature:max, 1-ring), "curvature:max:0.06",
/// "curvature-jet:mean", "roughness::0.01".

#include <array>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "mrf/mesh/curvature_result.hpp"
#include "mrf/mesh/surface_mesh.hpp"

namespace mrf::mesh {

enum class AttributeKind { curvature, curvature_jet, roughness };

/// The names of the attribute kinds, each with its estimator.
inline constexpr std::array<EnumName<AttributeKind>, 3> attribute_kind_names{{
    {AttributeKind::curvature, "curvature", "normal cycle"},
    {AttributeKind::curvature_jet, "curvature-jet", "jet fitting"},
    {AttributeKind::roughness, "roughness", "see docs/attributes.md"},
}};

/// The name of kind in attribute_kind_names: "curvature", "curvature-jet" or "roughness".
constexpr std::string_view to_string(AttributeKind kind) { return enum_name(attribute_kind_names, kind); }

struct AttributeSpec {
  AttributeKind kind = AttributeKind::curvature;
  /// Which curvature scalar (ignored by roughness).
  CurvatureMeasure measure = CurvatureMeasure::max;
  /// p, fraction of the largest bounding-box side; 0 = the kind's ring neighbourhood.
  double radius = 0.0;
  /// Worker threads, 0 = all cores (not part of the spec string).
  unsigned threads = 0;
  /// Called when a step of the computation starts, with a line naming the
  /// estimator (and for roughness each of its steps), for progress; may be
  /// empty (not part of the spec string).
  std::function<void(std::string_view step)> on_stage;
};

/// How a spec is computed, beside the spec string: what vertex_attribute and
/// element_attribute copy into the AttributeSpec they parse.
struct AttributeOptions {
  /// Worker threads, 0 = all cores; the values do not depend on it.
  unsigned threads = 0;
  /// AttributeSpec::on_stage (and the shape diameter function's step); may be empty.
  std::function<void(std::string_view step)> on_stage;
};

/// Parses a spec string (grammar above).
/// \throws mrf::Error naming the spec and the fault: unknown kind or measure,
///         a measure given to roughness, a radius that is not a number, < 0
///         or > 10, or more than three fields
AttributeSpec parse_attribute_spec(const std::string& text);

/// True when the text before the first ':' is one of the kinds above, i.e.
/// when the spec is meant for parse_attribute_spec.
bool is_geometric_attribute_spec(const std::string& text);

/// Canonical spec string: "curvature:max" (ring) or "curvature:max:0.06";
/// "roughness" / "roughness::0.01".
std::string to_string(const AttributeSpec& spec);

/// Settings actually used, for the run report.
struct AttributeReport {
  std::string spec;             ///< canonical spec
  std::string kind;             ///< to_string(kind)
  std::string measure;          ///< to_string(measure); "" for roughness
  std::string estimator;        ///< one-line description of the method
  std::string neighbourhood;    ///< "ball", "1-ring", "2-ring" (curvature / jet), window for roughness
  double radius_fraction = 0;   ///< p (0 = ring)
  double radius = 0;            ///< r = p · bbox_max_side (0 = ring)
  double bbox_max_side = 0;     ///< largest bounding-box side L
  double mean_edge_length = 0;  ///< of the mesh
  unsigned threads = 0;         ///< worker threads used
  // Roughness only.
  int smoothing_iterations = 0;
  double smoothing_lambda = 0, smoothing_mu = 0;
  std::vector<std::string> warnings;  ///< one-line notes (small radius, isolated vertices, ...)
};

/// Computes the attribute of spec on mesh: #V values, entry i for Vertex_index(i).
/// `out` is overwritten with the settings used and the warnings.
/// \throws mrf::Error from the estimators (removed elements, degenerate mesh)
Eigen::VectorXd compute_attribute(const SurfaceMesh& mesh, const AttributeSpec& spec, AttributeReport& out);

}  // namespace mrf::mesh
