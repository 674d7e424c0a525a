// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file surface_mesh.hpp
/// The CGAL mesh type every mesh_adapter function works on.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

namespace mrf::mesh {

/// Kernel of all mesh computations (double coordinates, exact predicates).
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
/// Halfedge mesh; vertex i of the input file is Vertex_index(i).
using SurfaceMesh = CGAL::Surface_mesh<Point>;

}  // namespace mrf::mesh
