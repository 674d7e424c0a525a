// SPDX-License-Identifier: GPL-3.0-or-later
#include "mrf/mesh/curvature_result.hpp"

namespace mrf::mesh {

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
