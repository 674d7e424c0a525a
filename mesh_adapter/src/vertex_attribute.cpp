// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mesh/vertex_attribute.hpp>

#include <filesystem>

#include <mrf/error.hpp>
#include <mrf/format.hpp>
#include <mrf/mesh/dihedral_mean_curvature.hpp>
#include <mrf/mesh/attribute_spec.hpp>
#include <mrf/text_io.hpp>

namespace mrf::mesh {
const std::vector<std::string>& builtin_vertex_attributes() {
  static const std::vector<std::string> names{"mean-curvature", "x", "y", "z", "xyz"};
  return names;
}

Eigen::MatrixXd vertex_attribute(const MeshInput& input, const std::string& spec, AttributeReport* report,
                                 const AttributeOptions& options) {
  const SurfaceMesh& mesh = input.mesh;
  if (mesh.has_garbage()) throw Error("attribute '" + spec + "': the mesh has removed elements");
  const Eigen::Index n = static_cast<Eigen::Index>(mesh.number_of_vertices());

  if (is_geometric_attribute_spec(spec)) {
    AttributeReport local;
    AttributeSpec parsed = parse_attribute_spec(spec);
    parsed.threads = options.threads;
    parsed.on_stage = options.on_stage;
    return compute_attribute(mesh, parsed, report ? *report : local);
  }

  if (spec.starts_with("ply:")) {
    const std::string name = spec.substr(4);
    const auto [map, found] = mesh.property_map<SurfaceMesh::Vertex_index, double>(
        std::string(ply_property_prefix) + name);
    if (!found)
      throw Error("attribute '" + spec + "': " + input.path + " has no per-vertex PLY property '" +
                  name + "' (available: " + join(ply_vertex_property_names(mesh), ", ", "none") + ")");
    Eigen::MatrixXd values(n, 1);
    for (Eigen::Index i = 0; i < n; ++i) values(i, 0) = map[SurfaceMesh::Vertex_index(static_cast<SurfaceMesh::size_type>(i))];
    return values;
  }

  if (spec == "mean-curvature") return dihedral_mean_curvature(mesh);
  if (spec == "x" || spec == "y" || spec == "z" || spec == "xyz") {
    Eigen::MatrixXd xyz(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Point& p = mesh.point(SurfaceMesh::Vertex_index(static_cast<SurfaceMesh::size_type>(i)));
      xyz.row(i) << p.x(), p.y(), p.z();
    }
    if (spec == "xyz") return xyz;
    return xyz.col(spec[0] - 'x');
  }

  std::error_code ec;
  if (!std::filesystem::exists(spec, ec))
    throw Error("attribute '" + spec + "': no such file or built-in (built-ins: curvature[:MEASURE[:P]], "
                "curvature-jet[:MEASURE[:P]], roughness[::P], " + join(builtin_vertex_attributes()) + ", ply:NAME)");
  return read_matrix_file(spec, static_cast<std::size_t>(n), "vertex");
}

}  // namespace mrf::mesh
