// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file vertex_attribute.hpp
/// Per-vertex attributes (the observations of the MRF) named by a spec string.

#include <string>
#include <vector>

#include <Eigen/Core>

#include <mrf/mesh/attribute_spec.hpp>
#include <mrf/mesh/read_mesh.hpp>

namespace mrf::mesh {

/// Names of the attributes vertex_attribute computes itself:
/// "mean-curvature" (dihedral_mean_curvature, #V by 1), "x", "y", "z" (one
/// coordinate, #V by 1) and "xyz" (#V by 3).
const std::vector<std::string>& builtin_vertex_attributes();

/// Resolves an attribute spec to a #V by d matrix, row i for Vertex_index(i):
/// - "curvature[:MEASURE[:P]]", "curvature-jet[:…]", "roughness[::P]": the
///   geometric attributes of attribute_spec.hpp (#V by 1), settings and
///   warnings written to *report when given;
/// - "ply:NAME": the per-vertex PLY property NAME of the input file (#V by 1);
/// - a name of builtin_vertex_attributes(): computed from the mesh;
/// - anything else: a text file read by mrf::read_matrix_file, which must have
///   one row per vertex (#V by d, d its column count).
///
/// \param input     mesh as read by read_mesh
/// \param spec      attribute spec, as above
/// \param report    settings and warnings of a geometric attribute; untouched otherwise
/// \param options   threads and progress callback of a geometric attribute
/// \throws mrf::Error naming the spec for an absent PLY property (listing the
///         available ones) or a spec that is neither a built-in nor an existing
///         file (listing the geometric kinds and the built-ins); errors of
///         read_matrix_file otherwise
Eigen::MatrixXd vertex_attribute(const MeshInput& input, const std::string& spec, AttributeReport* report = nullptr,
                                 const AttributeOptions& options = {});

}  // namespace mrf::mesh
