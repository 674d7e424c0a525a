// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mesh/element_attribute.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <boost/property_map/property_map.hpp>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/exceptions.h>
#include <CGAL/mesh_segmentation.h>

#include <mrf/error.hpp>
#include <mrf/format.hpp>
#include <mrf/mesh/shape_diameter.hpp>
#include <mrf/mesh/vertex_attribute.hpp>
#include <mrf/text_io.hpp>

#include "dihedral_angles.hpp"

namespace mrf::mesh {
namespace {

using FI = SurfaceMesh::Face_index;

Eigen::MatrixXd face_sdf(const MeshInput& input, const std::string& spec, AttributeReport* report,
                         const AttributeOptions& options) {
  const SurfaceMesh& mesh = input.mesh;
  if (mesh.number_of_faces() == 0) throw Error("attribute '" + spec + "': " + input.path + " has no faces");
  ShapeDiameterOptions o;
  o.threads = options.threads;
  if (options.on_stage) options.on_stage("shape diameter function (25 rays per face)");
  ShapeDiameterResult r;
  try {
    r = shape_diameter(mesh, o);
  } catch (const Error& e) {
    throw Error("attribute '" + spec + "' of " + input.path + ": " + e.what());
  }
  if (report) {
    *report = AttributeReport{};
    report->spec = spec;
    report->kind = "sdf";
    report->estimator = "shape diameter function: 25 rays in a 120-degree cone around the inward normal (Embree), "
                        "outliers beyond 1.5 median absolute deviations dropped, bilateral smoothing, scaled to [0, 1]";
    report->threads = r.threads;
    if (r.degenerate_faces)
      report->warnings.push_back(std::to_string(r.degenerate_faces) +
                                 " degenerate faces cast no ray; their values are their neighbours' mean");
    if (r.faces_without_value)
      report->warnings.push_back(std::to_string(r.faces_without_value) +
                                 " faces had no ray meeting the mesh from inside (open or inward-oriented there?); "
                                 "their values are their neighbours' mean");
  }
  return Eigen::Map<const Eigen::VectorXd>(r.values.data(), static_cast<Eigen::Index>(r.values.size()));
}

Eigen::MatrixXd face_sdf_cgal(const MeshInput& input, const std::string& spec, const AttributeOptions& options) {
  const SurfaceMesh& mesh = input.mesh;
  if (mesh.number_of_faces() == 0) throw Error("attribute '" + spec + "': " + input.path + " has no faces");
  for (const FI f : mesh.faces())
    if (mesh.degree(f) != 3)
      throw Error("attribute '" + spec + "': the shape diameter function needs a triangle mesh, but face " +
                  std::to_string(f.idx()) + " of " + input.path + " has " + std::to_string(mesh.degree(f)) +
                  " vertices");
  std::vector<double> values(mesh.number_of_faces(), 0.0);
  const auto map = boost::make_iterator_property_map(values.begin(), get(boost::face_index, mesh));
  if (options.on_stage) options.on_stage("shape diameter function (CGAL, 25 rays per face)");
  try {
    CGAL::sdf_values(mesh, map);  // 2π/3 cone, 25 rays, postprocessed: CGAL's defaults
  } catch (const CGAL::Failure_exception& e) {
    throw Error("attribute '" + spec + "': CGAL::sdf_values failed on " + input.path + " (" +
                (e.message().empty() ? e.expression() : e.message()) + ")");
  }
  Eigen::MatrixXd out(static_cast<Eigen::Index>(values.size()), 1);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]))
      throw Error("attribute '" + spec + "': the shape diameter function of face " + std::to_string(i) +
                  " of " + input.path + " is not finite (degenerate face?)");
    out(static_cast<Eigen::Index>(i), 0) = values[i];
  }
  return out;
}

Eigen::MatrixXd face_attribute(const MeshInput& input, const std::string& spec, AttributeReport* report,
                               const AttributeOptions& options) {
  const SurfaceMesh& mesh = input.mesh;
  const auto n = static_cast<Eigen::Index>(mesh.number_of_faces());

  if (spec.starts_with("vertex:")) {
    const Eigen::MatrixXd v = vertex_attribute(input, spec.substr(7), report, options);
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, v.cols());
    for (const FI f : mesh.faces()) {
      int corners = 0;
      for (const auto w : mesh.vertices_around_face(mesh.halfedge(f))) {
        out.row(f.idx()) += v.row(w.idx());
        ++corners;
      }
      out.row(f.idx()) /= corners;
    }
    return out;
  }

  if (spec.starts_with("ply:")) {
    const std::string name = spec.substr(4);
    const auto [map, found] = mesh.property_map<FI, double>(std::string(ply_face_property_prefix) + name);
    if (!found)
      throw Error("attribute '" + spec + "': " + input.path + " has no per-face PLY property '" + name +
                  "' (available: " + join(ply_face_property_names(mesh), ", ", "none") + ")");
    Eigen::MatrixXd out(n, 1);
    for (const FI f : mesh.faces()) out(f.idx(), 0) = map[f];
    return out;
  }

  if (spec == "sdf") return face_sdf(input, spec, report, options);
  if (spec == "sdf-cgal") return face_sdf_cgal(input, spec, options);
  if (spec == "area") {
    Eigen::MatrixXd out(n, 1);
    for (const FI f : mesh.faces()) out(f.idx(), 0) = std::sqrt(detail::newell(mesh, f).squared_length()) / 2;
    return out;
  }

  std::error_code ec;
  if (!std::filesystem::exists(spec, ec))
    throw Error("attribute '" + spec + "': no such file or face built-in (built-ins: " +
                join(builtin_element_attributes(SiteKind::face)) + ", vertex:SPEC, ply:NAME)");
  return read_matrix_file(spec, static_cast<std::size_t>(n), "face");
}

Eigen::MatrixXd edge_attribute(const MeshInput& input, const std::string& spec, AttributeReport* report,
                               const AttributeOptions& options) {
  const SurfaceMesh& mesh = input.mesh;
  const std::vector<SurfaceMesh::Edge_index> edges = ordered_edges(mesh);
  const auto n = static_cast<Eigen::Index>(edges.size());

  if (spec.starts_with("vertex:")) {
    const Eigen::MatrixXd v = vertex_attribute(input, spec.substr(7), report, options);
    Eigen::MatrixXd out(n, v.cols());
    for (Eigen::Index i = 0; i < n; ++i)
      out.row(i) = (v.row(mesh.vertex(edges[i], 0).idx()) + v.row(mesh.vertex(edges[i], 1).idx())) / 2;
    return out;
  }
  if (spec.starts_with("ply:"))
    throw Error("attribute '" + spec + "': PLY properties are read for vertex and face sites only");

  if (spec == "length") {
    Eigen::MatrixXd out(n, 1);
    for (Eigen::Index i = 0; i < n; ++i)
      out(i, 0) = std::sqrt(CGAL::squared_distance(mesh.point(mesh.vertex(edges[i], 0)),
                                                   mesh.point(mesh.vertex(edges[i], 1))));
    return out;
  }
  if (spec == "dihedral") {
    const std::vector<double> angle = detail::signed_dihedral_angles(mesh);
    Eigen::MatrixXd out(n, 1);
    for (Eigen::Index i = 0; i < n; ++i) out(i, 0) = angle[edges[i].idx()];
    return out;
  }

  std::error_code ec;
  if (!std::filesystem::exists(spec, ec))
    throw Error("attribute '" + spec + "': no such file or edge built-in (built-ins: " +
                join(builtin_element_attributes(SiteKind::edge)) + ", vertex:SPEC)");
  return read_matrix_file(spec, static_cast<std::size_t>(n), "edge");
}

}  // namespace

const std::vector<std::string>& builtin_element_attributes(SiteKind kind) {
  static const std::vector<std::string> face{"sdf", "sdf-cgal", "area"}, edge{"dihedral", "length"};
  switch (kind) {
    case SiteKind::vertex: return builtin_vertex_attributes();
    case SiteKind::edge: return edge;
    case SiteKind::face: return face;
  }
  return builtin_vertex_attributes();
}

Eigen::MatrixXd element_attribute(const MeshInput& input, SiteKind kind, const std::string& spec,
                                  AttributeReport* report, const AttributeOptions& options) {
  if (kind == SiteKind::vertex) return vertex_attribute(input, spec, report, options);
  if (input.mesh.has_garbage()) throw Error("attribute '" + spec + "': the mesh has removed elements");
  return kind == SiteKind::face ? face_attribute(input, spec, report, options)
                                 : edge_attribute(input, spec, report, options);
}

}  // namespace mrf::mesh
