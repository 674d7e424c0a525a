// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file curvature_result.hpp
/// Per-vertex principal curvatures, shared by every curvature estimator.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <mrf/enum_names.hpp>

namespace mrf::mesh {

/// Which scalar of a CurvatureResult an attribute reads.
enum class CurvatureMeasure {
  max,     ///< κmax, signed
  min,     ///< κmin, signed
  mean,    ///< H = (κmax + κmin) / 2
  gauss,   ///< K = κmax κmin
  absmax,  ///< |κ|max = max(|κmax|, |κmin|)
};

/// The names of the measures as written in attribute specs (max is the default).
inline constexpr std::array<EnumName<CurvatureMeasure>, 5> curvature_measure_names{{
    {CurvatureMeasure::max, "max", "default"},
    {CurvatureMeasure::min, "min", ""},
    {CurvatureMeasure::mean, "mean", ""},
    {CurvatureMeasure::gauss, "gauss", ""},
    {CurvatureMeasure::absmax, "absmax", ""},
}};

/// Name of a measure in curvature_measure_names: "max", "min", "mean", "gauss", "absmax".
constexpr std::string_view to_string(CurvatureMeasure m) { return enum_name(curvature_measure_names, m); }

/// Principal curvatures of #V vertices.
///
/// Sign convention: curvature is positive where the surface is convex with
/// respect to the outward normal of a consistently oriented mesh (a sphere of
/// radius R with outward facets has κmax = κmin = +1/R). Units: 1 / length.
/// Vertices without any estimate (isolated vertices, degenerate
/// neighbourhoods) get 0 everywhere and are counted in `warnings`.
struct CurvatureResult {
  Eigen::VectorXd kappa_max;  ///< #V, signed κmax (κmax ≥ κmin)
  Eigen::VectorXd kappa_min;  ///< #V, signed κmin
  Eigen::VectorXd mean;       ///< #V, H = (κmax + κmin) / 2
  Eigen::VectorXd gauss;      ///< #V, K = κmax κmin
  Eigen::VectorXd abs_max;    ///< #V, max(|κmax|, |κmin|)
  Eigen::MatrixXd dir_max;    ///< #V by 3, unit direction of κmax (sign arbitrary)
  Eigen::MatrixXd dir_min;    ///< #V by 3, unit direction of κmin (sign arbitrary)
  Eigen::MatrixXd normal;     ///< #V by 3, unit outward normal the estimate used
  double radius = 0.0;        ///< absolute neighbourhood radius used; 0 = ring neighbourhoods
  std::vector<std::string> warnings;  ///< one-line notes for the run report

  /// #V vertices, every estimate 0 (what a vertex without one keeps), at `radius`.
  static CurvatureResult zeros(std::size_t vertices, double radius);
  /// The #V values of measure m.
  const Eigen::VectorXd& values(CurvatureMeasure m) const;
  /// Fills mean, gauss and abs_max from kappa_max and kappa_min.
  void finish_derived();
};

}  // namespace mrf::mesh
