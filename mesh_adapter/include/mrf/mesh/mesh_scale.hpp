// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file mesh_scale.hpp
/// Length scales of a mesh that relative radii refer to.

#include "mrf/mesh/surface_mesh.hpp"

namespace mrf::mesh {

/// Largest side L = max(x_max − x_min, y_max − y_min, z_max − z_min) of the
/// axis-aligned bounding box of all vertices (isolated ones included); 0 for
/// an empty mesh. Relative radii p of the attributes mean r = p · L.
double bounding_box_max_side(const SurfaceMesh& mesh);

/// Mean length of the #E edges; 0 when there are none.
double mean_edge_length(const SurfaceMesh& mesh);

}  // namespace mrf::mesh
