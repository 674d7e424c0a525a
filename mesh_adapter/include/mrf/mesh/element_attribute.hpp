// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file element_attribute.hpp
/// Per-element attributes (the observations of the MRF) for vertex, edge or
/// face sites, named by a spec string.

#include <string>
#include <vector>

#include <Eigen/Core>

#include <mrf/mesh/attribute_spec.hpp>
#include <mrf/mesh/element_sites.hpp>
#include <mrf/mesh/read_mesh.hpp>

namespace mrf::mesh {

/// Names of the attributes element_attribute computes itself for a kind:
/// vertex: builtin_vertex_attributes(); face: "sdf", "sdf-cgal", "area"; edge:
/// "dihedral", "length". (The "vertex:SPEC" and "ply:NAME" prefixes and file
/// names are accepted too, see element_attribute.)
const std::vector<std::string>& builtin_element_attributes(SiteKind kind);

/// Resolves an attribute spec to a #S by d matrix, row i for site i of
/// site_graph(input.mesh, kind) (vertex and face sites in index order, edge
/// sites in ordered_edges order).
///
/// vertex sites: vertex_attribute(input, spec), unchanged.
///
/// face sites (#F rows):
/// - "sdf": the shape diameter function (shape_diameter with its defaults:
///   cone angle 2π/3, 25 rays, postprocessed, i.e. smoothed and linearly
///   normalised to [0, 1] over the mesh); #F by 1. Needs a triangle mesh
///   with at least one face. `report` (when given) gets its settings and
///   the counts of degenerate faces and of faces no ray counted for;
/// - "sdf-cgal": the same definition computed by CGAL::sdf_values (its AABB
///   tree, one thread), for comparison;
/// - "area": face area, |Newell vector| / 2 (exact for triangles and planar
///   polygons); #F by 1;
/// - "vertex:SPEC": the vertex attribute SPEC (anything vertex_attribute
///   accepts: "vertex:z", "vertex:mean-curvature", "vertex:ply:quality",
///   "vertex:FILE" with one row per vertex), averaged over the face's corners;
///   #F by d;
/// - "ply:NAME": the per-face PLY property NAME of the input file; #F by 1;
/// - anything else: a text file (mrf::read_matrix_file) with one row per face.
///
/// edge sites (#E rows):
/// - "dihedral": signed angle between the normals of the edge's two faces,
///   in [-π, π]: atan2((n1 × n2) · u, n1 · n2), n1 the unit normal of the face
///   of a halfedge h running along u (unit) and n2 that of the opposite face.
///   With consistently oriented faces whose normals point outward this is
///   positive where the surface is convex (a ridge), negative where it is
///   concave, 0 where it is flat; π/2 on the edges of a cube. 0 on border
///   edges. Polygon normals are Newell normals; a degenerate face gives 0;
///   #E by 1;
/// - "length": Euclidean edge length; #E by 1;
/// - "vertex:SPEC": the vertex attribute SPEC averaged over the two
///   endpoints; #E by d;
/// - anything else: a text file with one row per edge, in edge-site order.
///
/// \param input     mesh as read by read_mesh (no removed elements)
/// \param kind      which elements are the sites
/// \param spec      attribute spec, as above
/// \param report    settings and warnings of a geometric vertex attribute
///                  (vertex sites, or "vertex:SPEC"); untouched otherwise
/// \param options   threads of a geometric vertex attribute, and a callback
///                  called with the name of each long step (that attribute's,
///                  the shape diameter function's), for progress
/// \throws mrf::Error naming the spec for "sdf" on a mesh with a non-triangle
///         face or without faces, an absent PLY face property (listing the
///         available ones), "ply:" on edge sites, or a spec that is neither a
///         built-in nor an existing file (listing the built-ins); a wrong row
///         count names the file and the expected count ("... (one per face)");
///         errors of vertex_attribute for "vertex:SPEC"
Eigen::MatrixXd element_attribute(const MeshInput& input, SiteKind kind, const std::string& spec,
                                  AttributeReport* report = nullptr,
                                  const AttributeOptions& options = {});

}  // namespace mrf::mesh
