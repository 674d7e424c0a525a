// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh_arrays.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "mrf/error.hpp"
#include "mrf/mesh/mesh_scale.hpp"

namespace mrf::mesh::detail {

namespace {

Eigen::Vector3d to_eigen(const Point& p) { return {p.x(), p.y(), p.z()}; }

// Breadth-first order of the vertices, component by component (seeded by the
// smallest unvisited index, so it depends on connectivity only).
std::vector<std::uint32_t> breadth_first_order(const SurfaceMesh& mesh) {
  const std::size_t n = mesh.number_of_vertices();
  std::vector<std::uint32_t> order;
  order.reserve(n);
  std::vector<char> seen(n, 0);
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (seen[seed]) continue;
    seen[seed] = 1;
    std::size_t head = order.size();
    order.push_back(static_cast<std::uint32_t>(seed));
    for (; head < order.size(); ++head) {
      const SurfaceMesh::Vertex_index v(order[head]);
      if (mesh.halfedge(v) == SurfaceMesh::null_halfedge()) continue;
      for (auto h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh)) {
        const auto u = mesh.source(h).idx();
        if (!seen[u]) {
          seen[u] = 1;
          order.push_back(u);
        }
      }
    }
  }
  return order;
}

// Permutation sorting items by key (ties by original index): new -> old.
// The keys are vertex indices, below `keys`, so a counting sort, stable by
// construction, does it in linear time.
std::vector<std::uint32_t> order_by_key(const std::vector<std::uint32_t>& key, std::size_t keys) {
  std::vector<std::uint32_t> start(keys + 1, 0);
  for (const std::uint32_t k : key) ++start[k + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> order(key.size());
  for (std::uint32_t i = 0; i < key.size(); ++i) order[start[key[i]]++] = i;
  return order;
}

}  // namespace

void check_mesh(const SurfaceMesh& mesh, const char* who) {
  if (mesh.has_garbage())
    throw Error(std::string(who) + ": the mesh has removed elements; call collect_garbage() first");
}

MeshArrays build_mesh_arrays(const SurfaceMesh& mesh, bool edge_geometry) {
  using VI = SurfaceMesh::Vertex_index;
  using FI = SurfaceMesh::Face_index;
  using EI = SurfaceMesh::Edge_index;
  MeshArrays m;
  m.nv = mesh.number_of_vertices();
  m.nf = mesh.number_of_faces();
  m.ne = mesh.number_of_edges();

  // Internal numbering.
  m.original_vertex = breadth_first_order(mesh);
  m.internal_vertex.assign(m.nv, 0);
  for (std::uint32_t i = 0; i < m.nv; ++i) m.internal_vertex[m.original_vertex[i]] = i;
  const auto& iv = m.internal_vertex;
  std::vector<std::uint32_t> key(m.nf);
  for (auto f : mesh.faces()) {
    std::uint32_t k = UINT32_MAX;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) k = std::min(k, iv[v.idx()]);
    key[f.idx()] = k;
  }
  const std::vector<std::uint32_t> face_old = order_by_key(key, m.nv);
  std::vector<std::uint32_t> face_new(m.nf);
  for (std::uint32_t i = 0; i < m.nf; ++i) face_new[face_old[i]] = i;
  key.assign(m.ne, 0);
  for (auto e : mesh.edges())
    key[e.idx()] = std::min(iv[mesh.vertex(e, 0).idx()], iv[mesh.vertex(e, 1).idx()]);
  const std::vector<std::uint32_t> edge_old = order_by_key(key, m.nv);
  std::vector<std::uint32_t> edge_new(m.ne);
  for (std::uint32_t i = 0; i < m.ne; ++i) edge_new[edge_old[i]] = i;

  m.pos.resize(m.nv);
  for (std::uint32_t i = 0; i < m.nv; ++i) m.pos[i] = to_eigen(mesh.point(VI(m.original_vertex[i])));

  m.bbox_max_side = bounding_box_max_side(mesh);

  // Faces: corners, fan area, Newell normal.
  m.face_begin.assign(m.nf + 1, 0);
  m.corners.reserve(mesh.number_of_halfedges() / 2 + 8);
  m.face_area.assign(m.nf, 0.0);
  m.face_normal.assign(m.nf, Eigen::Vector3d::Zero());
  for (std::uint32_t fi = 0; fi < m.nf; ++fi) {
    const FI f(face_old[fi]);
    m.face_begin[fi] = static_cast<std::uint32_t>(m.corners.size());
    for (auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
      const auto g = mesh.face(mesh.opposite(h));
      m.corners.push_back({iv[mesh.source(h).idx()], edge_new[mesh.edge(h).idx()],
                           g == SurfaceMesh::null_face() ? -1 : static_cast<std::int32_t>(face_new[g.idx()])});
    }
    const std::uint32_t b = m.face_begin[fi];
    const std::uint32_t e = static_cast<std::uint32_t>(m.corners.size());
    Eigen::Vector3d newell = Eigen::Vector3d::Zero();
    for (std::uint32_t k = b; k < e; ++k)
      newell += m.pos[m.corners[k].vertex].cross(m.pos[m.corners[k + 1 < e ? k + 1 : b].vertex]);
    const Eigen::Vector3d& p0 = m.pos[m.corners[b].vertex];
    double area = 0.0;
    for (std::uint32_t k = b + 1; k + 1 < e; ++k)
      area += 0.5 * (m.pos[m.corners[k].vertex] - p0).cross(m.pos[m.corners[k + 1].vertex] - p0).norm();
    m.face_area[fi] = area;
    const double nn = newell.norm();
    if (nn > 0.0) m.face_normal[fi] = newell / nn;
  }
  m.face_begin[m.nf] = static_cast<std::uint32_t>(m.corners.size());

  // Edges.
  // Each record written once, while its cache line is at hand, rather than
  // zeroed for the whole array first.
  m.edges.reserve(m.ne);
  double total_length = 0.0;
  for (std::uint32_t ei = 0; ei < m.ne; ++ei) {
    const auto h = mesh.halfedge(EI(edge_old[ei]));
    const std::uint32_t a = iv[mesh.source(h).idx()], b = iv[mesh.target(h).idx()];
    const Eigen::Vector3d d = m.pos[b] - m.pos[a];
    const double len = d.norm();
    EdgeRecord& rec = m.edges.emplace_back(EdgeRecord{{a, b}, len, {0, 0, 0, 0, 0, 0}});
    total_length += len;
    if (!edge_geometry || len <= 0.0) continue;
    const auto f1 = mesh.face(h), f2 = mesh.face(mesh.opposite(h));
    if (f1 == SurfaceMesh::null_face() || f2 == SurfaceMesh::null_face()) continue;
    const Eigen::Vector3d& n1 = m.face_normal[face_new[f1.idx()]];
    const Eigen::Vector3d& n2 = m.face_normal[face_new[f2.idx()]];
    if (n1.squaredNorm() == 0.0 || n2.squaredNorm() == 0.0) continue;
    const Eigen::Vector3d u = d / len;
    // h runs a -> b with f1 on its left: the edge is convex when n1 x n2 points along u.
    const double beta = std::atan2(n1.cross(n2).dot(u), n1.dot(n2));
    const double t[6] = {beta * u.x() * u.x(), beta * u.x() * u.y(), beta * u.x() * u.z(),
                         beta * u.y() * u.y(), beta * u.y() * u.z(), beta * u.z() * u.z()};
    std::copy(t, t + 6, rec.tensor);
  }
  m.mean_edge_length = m.ne > 0 ? total_length / static_cast<double>(m.ne) : 0.0;

  // Vertex -> faces and vertex -> vertices (internal indices).
  m.vf_begin.assign(m.nv + 1, 0);
  m.vv_begin.assign(m.nv + 1, 0);
  for (std::uint32_t vi = 0; vi < m.nv; ++vi) {
    const VI v(m.original_vertex[vi]);
    m.vf_begin[vi] = static_cast<std::uint32_t>(m.vf_face.size());
    m.vv_begin[vi] = static_cast<std::uint32_t>(m.vv_vertex.size());
    if (mesh.halfedge(v) == SurfaceMesh::null_halfedge()) continue;
    for (auto h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh)) {
      m.vv_vertex.push_back(iv[mesh.source(h).idx()]);
      const auto f = mesh.face(h);
      if (f != SurfaceMesh::null_face()) m.vf_face.push_back(face_new[f.idx()]);
    }
  }
  m.vf_begin[m.nv] = static_cast<std::uint32_t>(m.vf_face.size());
  m.vv_begin[m.nv] = static_cast<std::uint32_t>(m.vv_vertex.size());
  return m;
}

Eigen::Vector3d vertex_normal(const MeshArrays& m, std::uint32_t v) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (std::uint32_t k = m.vf_begin[v]; k < m.vf_begin[v + 1]; ++k) {
    const std::uint32_t f = m.vf_face[k];
    n += m.face_area[f] * m.face_normal[f];
  }
  const double nn = n.norm();
  return nn > 0.0 ? Eigen::Vector3d(n / nn) : Eigen::Vector3d::Zero();
}

}  // namespace mrf::mesh::detail
