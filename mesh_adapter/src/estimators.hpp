// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal entry points shared by the attribute implementations.

#include "mesh_arrays.hpp"
#include "mrf/mesh/curvature_result.hpp"

namespace mrf::mesh::detail {

/// Normal-cycle curvature on prebuilt arrays; abs_radius = 0 for the 1-ring mode.
/// Fills warnings only for vertices without faces.
CurvatureResult normal_cycle_on(const MeshArrays& m, double abs_radius, unsigned threads);

}  // namespace mrf::mesh::detail
