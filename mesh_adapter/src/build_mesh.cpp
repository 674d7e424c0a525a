// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <mrf/error.hpp>

#include "mesh_readers.hpp"

namespace mrf::mesh::detail {

MeshInput build_mesh(const std::string& path, Soup soup) {
  MeshInput input;
  input.path = path;
  input.warnings = std::move(soup.warnings);
  const std::size_t n = soup.points.size();
  if (n == 0) throw Error(path + ": no vertices");
  if (n >= std::numeric_limits<std::uint32_t>::max()) throw Error(path + ": too many vertices");

  SurfaceMesh& mesh = input.mesh;
  // A closed mesh has one edge per two face corners; an open one more, for
  // which the edge arrays grow as usual.
  const std::size_t faces = soup.face_count();
  mesh.reserve(static_cast<SurfaceMesh::size_type>(n),
               static_cast<SurfaceMesh::size_type>(std::min<std::size_t>(soup.corners.size() / 2 + 1, std::numeric_limits<std::uint32_t>::max() / 2)),
               static_cast<SurfaceMesh::size_type>(std::min<std::size_t>(faces, std::numeric_limits<std::uint32_t>::max())));
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = soup.points[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw Error(path + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
    mesh.add_vertex(Point(p[0], p[1], p[2]));
  }
  for (const auto& [name, values] : soup.vertex_properties) {
    auto [map, created] = mesh.add_property_map<SurfaceMesh::Vertex_index, double>(
        std::string(ply_property_prefix) + name, 0.0);
    if (!created) {
      input.warnings.push_back("PLY vertex property '" + name + "' is repeated; the first is kept");
      continue;
    }
    for (std::size_t i = 0; i < n; ++i) map[SurfaceMesh::Vertex_index(static_cast<SurfaceMesh::size_type>(i))] = values[i];
  }

  std::size_t degenerate = 0, rejected = 0, first_degenerate = 0, first_rejected = 0;
  std::vector<SurfaceMesh::Vertex_index> corners, distinct;
  std::vector<std::size_t> kept;  // file index of each face of the mesh
  kept.reserve(faces);
  for (std::size_t f = 0; f < faces; ++f) {
    corners.clear();
    for (std::size_t c = soup.face_starts[f]; c < soup.face_starts[f + 1]; ++c) {
      const std::int64_t v = soup.corners[c];
      if (v < 0 || static_cast<std::uint64_t>(v) >= n)
        throw Error(path + ": face " + std::to_string(f) + " has vertex index " + std::to_string(v) +
                    ", out of range [0, " + std::to_string(n) + ")");
      corners.emplace_back(static_cast<SurfaceMesh::size_type>(v));
    }
    distinct.assign(corners.begin(), corners.end());
    std::sort(distinct.begin(), distinct.end());
    const auto skip = [&] {
      SkippedFace& s = input.skipped_faces.emplace_back();
      s.index = f;
      for (const auto v : corners) s.vertices.push_back(static_cast<std::uint32_t>(v.idx()));
    };
    if (distinct.size() < 3 || std::adjacent_find(distinct.begin(), distinct.end()) != distinct.end()) {
      if (degenerate++ == 0) first_degenerate = f;
      skip();
      continue;
    }
    if (mesh.add_face(corners) != SurfaceMesh::null_face()) {
      kept.push_back(f);
    } else {
      if (rejected++ == 0) first_rejected = f;
      skip();
    }
  }
  for (const auto& [name, values] : soup.face_properties) {
    auto [map, created] = mesh.add_property_map<SurfaceMesh::Face_index, double>(
        std::string(ply_face_property_prefix) + name, 0.0);
    if (!created) {
      input.warnings.push_back("PLY face property '" + name + "' is repeated; the first is kept");
      continue;
    }
    for (std::size_t i = 0; i < kept.size(); ++i)
      map[SurfaceMesh::Face_index(static_cast<SurfaceMesh::size_type>(i))] = values[kept[i]];
  }
  if (degenerate > 0)
    input.warnings.push_back("skipped " + std::to_string(degenerate) +
                             (degenerate == 1 ? " face" : " faces") +
                             " with fewer than 3 distinct vertices (first: face " +
                             std::to_string(first_degenerate) + ")");
  if (rejected > 0)
    input.warnings.push_back("skipped " + std::to_string(rejected) +
                             (rejected == 1 ? " face that" : " faces that") +
                             " would make the mesh non-manifold or inconsistently oriented (first: face " +
                             std::to_string(first_rejected) + ")");
  return input;
}

}  // namespace mrf::mesh::detail
