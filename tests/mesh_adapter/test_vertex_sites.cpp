// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of mrf/mesh/vertex_sites.hpp: sites, triangle cliques and neighbours of a mesh.

#include <mrf/mesh/vertex_sites.hpp>

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include <mrf/error.hpp>
#include <mrf/mesh/read_mesh.hpp>

#include "io_test_util.hpp"

using namespace mrf::mesh;
using namespace mrf::mesh::io_test;

namespace {

using VI = SurfaceMesh::Vertex_index;

std::set<mrf::SiteIndex> neighbours_of(const mrf::SiteGraph& g, mrf::SiteIndex s) {
  const auto row = g.neighbours(s);
  return {row.begin(), row.end()};
}

// The unordered vertex set of a triple.
std::multiset<mrf::SiteIndex> as_set(const mrf::Triple& t) { return {t[0], t[1], t[2]}; }

TEST(VertexSites, ClosedMeshNeighboursAreEdgeNeighbours) {
  const SurfaceMesh sphere = test_sphere(2, 1.0);  // 162 vertices, 320 triangles
  const mrf::SiteGraph g = vertex_site_graph(sphere);
  ASSERT_EQ(g.size(), sphere.number_of_vertices());
  EXPECT_TRUE(g.pairs().empty());
  EXPECT_EQ(g.triples().size(), sphere.number_of_faces());
  std::size_t degree_sum = 0;
  for (const auto v : sphere.vertices()) {
    const auto s = static_cast<mrf::SiteIndex>(v.idx());
    std::set<mrf::SiteIndex> ring;
    for (const auto w : sphere.vertices_around_target(sphere.halfedge(v))) ring.insert(w.idx());
    EXPECT_EQ(neighbours_of(g, s), ring) << "vertex " << s;
    EXPECT_EQ(std::count_if(g.triples().begin(), g.triples().end(),
                            [&](const mrf::Triple& t) { return std::find(t.begin(), t.end(), s) != t.end(); }),
              static_cast<std::ptrdiff_t>(sphere.degree(v)));
    degree_sum += g.degree(s);
  }
  // Euler: the sum of degrees is twice the edge count; V - E + F = 2.
  EXPECT_EQ(degree_sum, 2 * sphere.number_of_edges());
  EXPECT_EQ(sphere.number_of_vertices() + sphere.number_of_faces(), sphere.number_of_edges() + 2);
  // On a closed mesh every edge lies in exactly two triangles.
  for (mrf::SiteIndex s = 0; s < g.size(); ++s)
    for (const mrf::NeighbourCliques& c : g.cliques_with(s)) EXPECT_EQ(c.triples, 2u);
}

TEST(VertexSites, SampleDinoDegrees) {
  const MeshInput in = read_mesh(data_file("dino.off"));
  const mrf::SiteGraph g = vertex_site_graph(in.mesh);
  ASSERT_EQ(g.size(), 3916u);
  EXPECT_EQ(g.triples().size(), 7828u);
  std::size_t degree_sum = 0;
  for (mrf::SiteIndex s = 0; s < g.size(); ++s) degree_sum += g.degree(s);
  EXPECT_EQ(degree_sum, 2 * in.mesh.number_of_edges());
}

TEST(VertexSites, QuadIsFanTriangulatedAndIsolatedVertexKept) {
  TempDir dir;
  // Quad 0 1 2 3, pentagon 1 4 5 6 2 sharing edge 1-2, isolated vertex 7.
  const MeshInput in = read_mesh(dir.write("poly.off",
                                           "OFF\n8 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                                           "2 0 0\n3 0.5 0\n2 1 0\n9 9 9\n"
                                           "4 0 1 2 3\n5 1 4 5 6 2\n"));
  const mrf::SiteGraph g = vertex_site_graph(in.mesh);
  ASSERT_EQ(g.size(), 8u);
  ASSERT_EQ(g.triples().size(), 2u + 3u);
  // Fans from each face's first vertex: 2 triangles for the quad, 3 for the pentagon.
  std::multiset<std::multiset<mrf::SiteIndex>> quad{as_set(g.triples()[0]), as_set(g.triples()[1])};
  const bool fan0 = quad == std::multiset<std::multiset<mrf::SiteIndex>>{{0, 1, 2}, {0, 2, 3}};
  const bool fan1 = quad == std::multiset<std::multiset<mrf::SiteIndex>>{{1, 2, 3}, {1, 3, 0}};
  EXPECT_TRUE(fan0 || fan1);
  std::set<mrf::SiteIndex> pentagon_sites;
  for (int t = 2; t < 5; ++t)
    for (auto s : g.triples()[t]) pentagon_sites.insert(s);
  EXPECT_EQ(pentagon_sites, (std::set<mrf::SiteIndex>{1, 2, 4, 5, 6}));
  EXPECT_EQ(g.degree(7), 0u);
  EXPECT_TRUE(std::none_of(g.triples().begin(), g.triples().end(),
                           [](const mrf::Triple& t) { return std::find(t.begin(), t.end(), 7u) != t.end(); }));
  // Quad corners: every vertex sees its two edge neighbours, plus the diagonal at fan ends.
  EXPECT_TRUE(neighbours_of(g, 3).count(0) && neighbours_of(g, 3).count(2));
}

TEST(VertexSites, SingleTriangleAndEmptyMesh) {
  SurfaceMesh m;
  const VI a = m.add_vertex(Point(0, 0, 0)), b = m.add_vertex(Point(1, 0, 0)), c = m.add_vertex(Point(0, 1, 0));
  m.add_face(a, b, c);
  const mrf::SiteGraph g = vertex_site_graph(m);
  EXPECT_EQ(g.size(), 3u);
  ASSERT_EQ(g.triples().size(), 1u);
  EXPECT_EQ(as_set(g.triples()[0]), (std::multiset<mrf::SiteIndex>{0, 1, 2}));
  for (mrf::SiteIndex s = 0; s < 3; ++s) EXPECT_EQ(g.degree(s), 2u);
  EXPECT_EQ(vertex_site_graph(SurfaceMesh()).size(), 0u);
}

TEST(VertexSites, GarbageIsRefused) {
  SurfaceMesh m = test_sphere(0, 1.0);
  m.remove_face(*m.faces().begin());
  ASSERT_TRUE(m.has_garbage());
  EXPECT_THROW(vertex_site_graph(m), mrf::Error);
  m.collect_garbage();
  EXPECT_EQ(vertex_site_graph(m).triples().size(), 19u);
}

}  // namespace

TEST(VertexSites, SameGraphOnAnyNumberOfThreads) {
  // Grids of 300 × 240 squares (more than one chunk of faces): with every
  // third square a quad (the path that counts each chunk's triples), and with
  // every square split into two triangles (the one-pass path).
  const int W = 300, H = 240;
  auto grid = [&](bool quads) {
    SurfaceMesh m;
    std::vector<VI> v;
    for (int j = 0; j <= H; ++j)
      for (int i = 0; i <= W; ++i) v.push_back(m.add_vertex({double(i), double(j), 0.0}));
    auto at = [&](int i, int j) { return v[static_cast<std::size_t>(j * (W + 1) + i)]; };
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i) {
        if (quads && (i + j) % 3 == 0) {
          m.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
        } else {
          m.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1));
          m.add_face(at(i, j), at(i + 1, j + 1), at(i, j + 1));
        }
      }
    return m;
  };
  for (bool quads : {true, false}) {
    const SurfaceMesh m = grid(quads);
    ASSERT_GT(m.number_of_faces(), 65536u);  // more than one chunk of faces
    const mrf::SiteGraph one = vertex_site_graph(m, 1);
    EXPECT_EQ(one.triples().size(), static_cast<std::size_t>(2 * W * H));  // a quad: two fan triangles
    for (int threads : {2, 0}) {
      const mrf::SiteGraph many = vertex_site_graph(m, threads);
      EXPECT_EQ(many.triples(), one.triples()) << threads << quads;
      EXPECT_TRUE(std::ranges::equal(many.neighbour_sites(), one.neighbour_sites())) << threads << quads;
      EXPECT_TRUE(std::ranges::equal(many.neighbour_offsets(), one.neighbour_offsets())) << threads << quads;
    }
    EXPECT_THROW(vertex_site_graph(m, -1), mrf::Error);
  }
}
