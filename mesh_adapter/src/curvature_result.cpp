// SPDX-License-Identifier: GPL-3.0-or-later
#include "mrf/mesh/curvature_result.hpp"

namespace mrf::mesh {

CurvatureResult CurvatureResult::zeros(std::size_t vertices, double radius) {
  const auto n = static_cast<Eigen::Index>(vertices);
  CurvatureResult r;
  r.kappa_max = r.kappa_min = Eigen::VectorXd::Zero(n);
  r.dir_max = r.dir_min = r.normal = Eigen::MatrixXd::Zero(n, 3);
  r.radius = radius;
  return r;
}

const Eigen::VectorXd& CurvatureResult::values(CurvatureMeasure m) const {
  switch (m) {
    case CurvatureMeasure::max: return kappa_max;
    case CurvatureMeasure::min: return kappa_min;
    case CurvatureMeasure::mean: return mean;
    case CurvatureMeasure::gauss: return gauss;
    case CurvatureMeasure::absmax: return abs_max;
  }
  return kappa_max;
}

void CurvatureResult::finish_derived() {
  mean = 0.5 * (kappa_max + kappa_min);
  gauss = kappa_max.cwiseProduct(kappa_min);
  abs_max = kappa_max.cwiseAbs().cwiseMax(kappa_min.cwiseAbs());
}

}  // namespace mrf::mesh
