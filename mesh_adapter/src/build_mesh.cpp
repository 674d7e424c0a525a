// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <mrf/error.hpp>

#include "mesh_readers.hpp"

namespace mrf::mesh::detail {

namespace {

// The vertices of point(i), i < n, checked finite; room for `faces` faces
// with `corners` corners in all.
template <class PointAt>
void add_vertices(MeshInput& input, const std::string& path, std::size_t n, PointAt point, std::size_t faces,
                  std::size_t corners) {
  if (n == 0) throw Error(path + ": no vertices");
  if (n >= std::numeric_limits<std::uint32_t>::max()) throw Error(path + ": too many vertices");
  SurfaceMesh& mesh = input.mesh;
  // A closed mesh has one edge per two face corners; an open one more, for
  // which the edge arrays grow as usual.
  constexpr std::size_t most = std::numeric_limits<std::uint32_t>::max() / 2;
  mesh.reserve(static_cast<SurfaceMesh::size_type>(n), static_cast<SurfaceMesh::size_type>(std::min(corners / 2 + 1, most)),
               static_cast<SurfaceMesh::size_type>(std::min(faces, most)));
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = point(i);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw Error(path + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
    mesh.add_vertex(Point(p[0], p[1], p[2]));
  }
}

// The faces face(f), f < count (each a range of vertex indices), skipped ones
// recorded with their warnings; returns the file index of each face kept.
template <class FaceAt>
std::vector<std::size_t> add_faces(MeshInput& input, const std::string& path, std::size_t count, FaceAt face,
                                   std::vector<std::string>& warnings) {
  SurfaceMesh& mesh = input.mesh;
  const std::size_t n = mesh.number_of_vertices();
  std::size_t degenerate = 0, rejected = 0, first_degenerate = 0, first_rejected = 0;
  std::vector<SurfaceMesh::Vertex_index> corners, distinct;
  std::vector<std::size_t> kept;  // file index of each face of the mesh
  kept.reserve(count);
  for (std::size_t f = 0; f < count; ++f) {
    corners.clear();
    for (const std::int64_t v : face(f)) {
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
  if (degenerate > 0)
    warnings.push_back("skipped " + std::to_string(degenerate) +
                             (degenerate == 1 ? " face" : " faces") +
                             " with fewer than 3 distinct vertices (first: face " +
                             std::to_string(first_degenerate) + ")");
  if (rejected > 0)
    warnings.push_back("skipped " + std::to_string(rejected) +
                             (rejected == 1 ? " face that" : " faces that") +
                             " would make the mesh non-manifold or inconsistently oriented (first: face " +
                             std::to_string(first_rejected) + ")");
  return kept;
}

// Each soup property as the mesh property prefix + NAME, element i taking
// values[source(i)] for i < count; a repeated name keeps the first.
template <class Index, class Source>
void add_properties(MeshInput& input, const std::vector<std::pair<std::string, std::vector<double>>>& properties,
                    std::string_view prefix, const char* element, std::size_t count, Source source) {
  for (const auto& [name, values] : properties) {
    auto [map, created] = input.mesh.add_property_map<Index, double>(std::string(prefix) + name, 0.0);
    if (!created) {
      input.warnings.push_back("PLY " + std::string(element) + " property '" + name +
                               "' is repeated; the first is kept");
      continue;
    }
    for (std::size_t i = 0; i < count; ++i) map[Index(static_cast<SurfaceMesh::size_type>(i))] = values[source(i)];
  }
}

template <class Index>
MeshInput arrays_to_mesh(std::span<const double> points, std::span<const Index> faces, std::size_t corners,
                         const std::string& name) {
  if (points.size() % 3 != 0) throw Error(name + ": the vertex array does not have 3 columns");
  if (corners < 3) throw Error(name + ": faces need at least 3 corners, got " + std::to_string(corners));
  if (faces.size() % corners != 0) throw Error(name + ": the face array does not have " + std::to_string(corners) +
                                               " columns");
  MeshInput input;
  input.path = name;
  add_vertices(input, name, points.size() / 3, [&](std::size_t i) { return points.subspan(3 * i, 3); },
               faces.size() / corners, faces.size());
  add_faces(input, name, faces.size() / corners, [&](std::size_t f) { return faces.subspan(f * corners, corners); },
            input.warnings);
  return input;
}

}  // namespace

MeshInput build_mesh(const std::string& path, Soup soup) {
  MeshInput input;
  input.path = path;
  input.warnings = std::move(soup.warnings);
  const std::size_t n = soup.points.size();
  add_vertices(input, path, n, [&](std::size_t i) { return soup.points[i]; }, soup.face_count(), soup.corners.size());
  add_properties<SurfaceMesh::Vertex_index>(input, soup.vertex_properties, ply_property_prefix, "vertex", n,
                                            [](std::size_t i) { return i; });
  std::vector<std::string> skips;  // after the property warnings
  const std::vector<std::size_t> kept = add_faces(
      input, path, soup.face_count(),
      [&](std::size_t f) {
        return std::span<const std::int64_t>(soup.corners).subspan(soup.face_starts[f],
                                                                   soup.face_starts[f + 1] - soup.face_starts[f]);
      },
      skips);
  add_properties<SurfaceMesh::Face_index>(input, soup.face_properties, ply_face_property_prefix, "face", kept.size(),
                                          [&](std::size_t i) { return kept[i]; });
  input.warnings.insert(input.warnings.end(), skips.begin(), skips.end());
  return input;
}

}  // namespace mrf::mesh::detail

namespace mrf::mesh {

MeshInput mesh_from_arrays(std::span<const double> points, std::span<const std::int64_t> faces, std::size_t corners,
                           const std::string& name) {
  return detail::arrays_to_mesh(points, faces, corners, name);
}

MeshInput mesh_from_arrays(std::span<const double> points, std::span<const std::int32_t> faces, std::size_t corners,
                           const std::string& name) {
  return detail::arrays_to_mesh(points, faces, corners, name);
}

}  // namespace mrf::mesh
