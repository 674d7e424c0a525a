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

using Vertex = SurfaceMesh::Vertex_index;
using Halfedge = SurfaceMesh::Halfedge_index;
using Face = SurfaceMesh::Face_index;

// The most edges or faces the arrays are sized for: a halfedge index is twice
// its edge's, and both are 32-bit.
constexpr std::size_t most_elements = std::numeric_limits<std::uint32_t>::max() / 2;

// The vertices of point(i), i < n, checked finite.
template <class PointAt>
void add_vertices(MeshInput& input, const std::string& path, std::size_t n, PointAt point) {
  if (n == 0) throw Error(path + ": no vertices");
  if (n >= std::numeric_limits<std::uint32_t>::max()) throw Error(path + ": too many vertices");
  SurfaceMesh& mesh = input.mesh;
  mesh.resize(static_cast<SurfaceMesh::size_type>(n), 0, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = point(i);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw Error(path + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
    mesh.point(Vertex(static_cast<SurfaceMesh::size_type>(i))) = Point(p[0], p[1], p[2]);
  }
}

// Adds faces to a mesh of isolated vertices one at a time with the rules of
// CGAL::Euler::add_face (the function behind Surface_mesh::add_face): the
// same faces are refused, and the kept ones get the same edge, halfedge and
// face indices, next and previous halfedges and vertex halfedges, so that
// every traversal of the mesh visits its elements in the same order. It
// differs in cost only: the edge and face arrays are sized up front and grow
// in blocks rather than one element at a time, and the per-face scratch
// vectors are kept between faces instead of allocated for each.
class FaceBuilder {
 public:
  // `edges` and `faces` are the expected counts, reserved up front.
  FaceBuilder(SurfaceMesh& mesh, const std::string& path, std::size_t edges, std::size_t faces)
      : mesh_(mesh),
        path_(path),
        edge_capacity_(std::clamp<std::size_t>(edges, 1, most_elements)),
        face_capacity_(std::clamp<std::size_t>(faces, 1, most_elements)) {
    resize_mesh(edge_capacity_, face_capacity_);
  }

  // Adds the face with corners v (at least 3, all different); false, with
  // the mesh unchanged, if it would make the mesh non-manifold or
  // inconsistently oriented.
  bool add(std::span<const Vertex> v) {
    const std::size_t n = v.size();
    halfedges_.resize(n);
    is_new_.resize(n);
    // Each corner must be on the border (or isolated), each existing side a
    // border halfedge.
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t ii = i + 1 == n ? 0 : i + 1;
      const Halfedge hv = mesh_.halfedge(v[i]);
      if (hv != SurfaceMesh::null_halfedge() && !border_around_target(hv)) return false;
      const Halfedge h = find_halfedge(v[i], v[ii]);
      halfedges_[i] = h;
      is_new_[i] = h == SurfaceMesh::null_halfedge();
      if (!is_new_[i] && !mesh_.is_border(h)) return false;
    }

    // Consecutive existing sides that are not consecutive on the border: the
    // patch between them moves to a free gap around their common vertex.
    next_cache_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t ii = i + 1 == n ? 0 : i + 1;
      if (is_new_[i] || is_new_[ii]) continue;
      const Halfedge inner_prev = halfedges_[i], inner_next = halfedges_[ii];
      if (mesh_.next(inner_prev) == inner_next) continue;
      Halfedge border_prev = mesh_.opposite(inner_next);
      do border_prev = mesh_.opposite(mesh_.next(border_prev));
      while (!mesh_.is_border(border_prev) || border_prev == inner_prev);
      const Halfedge border_next = mesh_.next(border_prev);
      if (border_next == inner_next) return false;  // no free gap
      next_cache_.emplace_back(border_prev, mesh_.next(inner_prev));
      next_cache_.emplace_back(mesh_.prev(inner_next), border_next);
      next_cache_.emplace_back(inner_prev, inner_next);
    }

    // The missing sides, in corner order.
    for (std::size_t i = 0; i < n; ++i)
      if (is_new_[i]) halfedges_[i] = new_edge(v[i], v[i + 1 == n ? 0 : i + 1]);

    const Face f = new_face();
    mesh_.set_halfedge(f, halfedges_[n - 1]);

    // Links around each corner, recorded and applied after the faces are set.
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t ii = i + 1 == n ? 0 : i + 1;
      const Vertex corner = v[ii];
      const Halfedge inner_prev = halfedges_[i], inner_next = halfedges_[ii];
      const int id = (is_new_[i] ? 1 : 0) | (is_new_[ii] ? 2 : 0);
      if (id != 0) {
        const Halfedge outer_prev = mesh_.opposite(inner_next), outer_next = mesh_.opposite(inner_prev);
        if (id == 1) {  // the side into the corner is new, the one out of it old
          const Halfedge border_prev = mesh_.prev(inner_next);
          next_cache_.emplace_back(border_prev, outer_next);
          mesh_.set_halfedge(corner, border_prev);
        } else if (id == 2) {  // the side into the corner is old, the one out of it new
          const Halfedge border_next = mesh_.next(inner_prev);
          next_cache_.emplace_back(outer_prev, border_next);
          mesh_.set_halfedge(corner, outer_prev);
        } else {  // both new: join a border through the corner if there is one
          Halfedge hv = mesh_.halfedge(corner);
          if (hv != SurfaceMesh::null_halfedge() && !mesh_.is_border(hv)) {
            const Halfedge start = hv;
            do hv = mesh_.opposite(mesh_.next(hv));
            while (hv != start && !mesh_.is_border(hv));
            if (!mesh_.is_border(hv)) hv = SurfaceMesh::null_halfedge();
          }
          if (hv == SurfaceMesh::null_halfedge()) {
            mesh_.set_halfedge(corner, outer_prev);
            next_cache_.emplace_back(outer_prev, outer_next);
          } else {
            next_cache_.emplace_back(hv, outer_next);
            next_cache_.emplace_back(outer_prev, mesh_.next(hv));
          }
        }
        next_cache_.emplace_back(inner_prev, inner_next);
      }
      mesh_.set_face(inner_prev, f);
    }
    for (const auto& [h, next] : next_cache_) mesh_.set_next(h, next);

    // Each corner's halfedge: one into it, on the border if any is.
    for (std::size_t i = 0; i < n; ++i) adjust_vertex_halfedge(v[i]);
    return true;
  }

  // Trims the edge and face arrays to the elements added.
  void finish() { resize_mesh(edges_, faces_); }

 private:
  void resize_mesh(std::size_t edges, std::size_t faces) {
    mesh_.resize(static_cast<SurfaceMesh::size_type>(mesh_.number_of_vertices()),
                 static_cast<SurfaceMesh::size_type>(edges), static_cast<SurfaceMesh::size_type>(faces));
  }

  // Whether a halfedge into target(h), circling from h, is on the border.
  bool border_around_target(Halfedge h) const {
    const Halfedge start = h;
    do {
      if (mesh_.is_border(h)) return true;
      h = mesh_.opposite(mesh_.next(h));
    } while (h != start);
    return false;
  }

  // The halfedge from source to target, or null.
  Halfedge find_halfedge(Vertex source, Vertex target) const {
    Halfedge h = mesh_.halfedge(target);
    if (h == SurfaceMesh::null_halfedge()) return h;
    const Halfedge start = h;
    do {
      if (mesh_.target(mesh_.opposite(h)) == source) return h;
      h = mesh_.opposite(mesh_.next(h));
    } while (h != start);
    return SurfaceMesh::null_halfedge();
  }

  // A new edge from a to b; returns its halfedge into b.
  Halfedge new_edge(Vertex a, Vertex b) {
    if (edges_ == edge_capacity_) {
      if (edge_capacity_ >= most_elements) throw Error(path_ + ": too many edges");
      // Small steps: resizing writes every new slot, and the vector's storage
      // grows geometrically anyway, so the slots past those used stay few.
      edge_capacity_ = std::min(edge_capacity_ + edge_capacity_ / 8 + 1024, most_elements);
      resize_mesh(edge_capacity_, face_capacity_);
    }
    const Halfedge h(static_cast<SurfaceMesh::size_type>(2 * edges_++));
    mesh_.set_target(h, b);
    mesh_.set_target(mesh_.opposite(h), a);
    mesh_.set_face(mesh_.opposite(h), SurfaceMesh::null_face());
    return h;
  }

  Face new_face() {
    if (faces_ == face_capacity_) {
      if (face_capacity_ >= most_elements) throw Error(path_ + ": too many faces");
      face_capacity_ = std::min(face_capacity_ + face_capacity_ / 8 + 1024, most_elements);
      resize_mesh(edge_capacity_, face_capacity_);
    }
    return Face(static_cast<SurfaceMesh::size_type>(faces_++));
  }

  void adjust_vertex_halfedge(Vertex v) {
    Halfedge h = mesh_.halfedge(v);
    if (h == SurfaceMesh::null_halfedge()) return;
    if (mesh_.target(h) != v) {
      h = mesh_.opposite(h);
      mesh_.set_halfedge(v, h);
    }
    const Halfedge start = h;
    do {
      if (mesh_.is_border(h)) {
        mesh_.set_halfedge(v, h);
        return;
      }
      h = mesh_.opposite(mesh_.next(h));
    } while (h != start);
  }

  SurfaceMesh& mesh_;
  const std::string& path_;  // for messages
  std::size_t edges_ = 0, faces_ = 0;  // in use
  std::size_t edge_capacity_, face_capacity_;
  std::vector<Halfedge> halfedges_;  // of the face being added, side i from corner i to corner i + 1
  std::vector<char> is_new_;
  std::vector<std::pair<Halfedge, Halfedge>> next_cache_;
};

// The faces face(f), f < count (each a range of vertex indices), skipped ones
// recorded with their warnings; returns the file index of each face kept.
// `corner_count` is the number of corners in all.
template <class FaceAt>
std::vector<std::size_t> add_faces(MeshInput& input, const std::string& path, std::size_t count,
                                   std::size_t corner_count, FaceAt face, std::vector<std::string>& warnings) {
  SurfaceMesh& mesh = input.mesh;
  const std::size_t n = mesh.number_of_vertices();
  // A closed mesh has one edge per two face corners; an open one more, for
  // which the edge arrays grow.
  FaceBuilder builder(mesh, path, corner_count / 2 + 1, count);
  std::size_t degenerate = 0, rejected = 0, first_degenerate = 0, first_rejected = 0;
  std::vector<Vertex> corners, distinct;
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
    bool repeated;
    if (corners.size() == 3) {
      repeated = corners[0] == corners[1] || corners[1] == corners[2] || corners[0] == corners[2];
    } else {
      distinct.assign(corners.begin(), corners.end());
      std::sort(distinct.begin(), distinct.end());
      repeated = std::adjacent_find(distinct.begin(), distinct.end()) != distinct.end();
    }
    const auto skip = [&] {
      SkippedFace& s = input.skipped_faces.emplace_back();
      s.index = f;
      for (const auto v : corners) s.vertices.push_back(static_cast<std::uint32_t>(v.idx()));
    };
    if (corners.size() < 3 || repeated) {
      if (degenerate++ == 0) first_degenerate = f;
      skip();
      continue;
    }
    if (builder.add(corners)) {
      kept.push_back(f);
    } else {
      if (rejected++ == 0) first_rejected = f;
      skip();
    }
  }
  builder.finish();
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
  add_vertices(input, name, points.size() / 3, [&](std::size_t i) { return points.subspan(3 * i, 3); });
  add_faces(input, name, faces.size() / corners, faces.size(),
            [&](std::size_t f) { return faces.subspan(f * corners, corners); }, input.warnings);
  return input;
}

}  // namespace

MeshInput build_mesh(const std::string& path, Soup soup) {
  MeshInput input;
  input.path = path;
  input.warnings = std::move(soup.warnings);
  const std::size_t n = soup.points.size();
  add_vertices(input, path, n, [&](std::size_t i) { return soup.points[i]; });
  add_properties<SurfaceMesh::Vertex_index>(input, soup.vertex_properties, ply_property_prefix, "vertex", n,
                                            [](std::size_t i) { return i; });
  std::vector<std::string> skips;  // after the property warnings
  const std::vector<std::size_t> kept = add_faces(
      input, path, soup.face_count(), soup.corners.size(),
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
