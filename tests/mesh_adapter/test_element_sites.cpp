// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of mrf/mesh/element_sites.hpp: edge order, face and edge cliques,
// regions of face sites, and planted partitions recovered by mrf::label.

#include <mrf/mesh/element_sites.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include <gtest/gtest.h>

#include <mrf/label.hpp>
#include <mrf/random.hpp>
#include <mrf/regions.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/vertex_sites.hpp>

#include "io_test_util.hpp"

using namespace mrf::mesh;
using namespace mrf::mesh::io_test;

namespace {

using VI = SurfaceMesh::Vertex_index;
using EdgePair = std::array<std::uint32_t, 2>;

std::set<mrf::SiteIndex> neighbours_of(const mrf::SiteGraph& g, mrf::SiteIndex s) {
  const auto row = g.neighbours(s);
  return {row.begin(), row.end()};
}

std::multiset<mrf::SiteIndex> as_set(const mrf::Triple& t) { return {t[0], t[1], t[2]}; }
std::set<mrf::SiteIndex> as_set(const mrf::Pair& p) { return {p[0], p[1]}; }

SurfaceMesh mesh_of(int vertices, const std::vector<std::vector<int>>& faces) {
  SurfaceMesh m;
  for (int i = 0; i < vertices; ++i) m.add_vertex(Point(i, i * i % 7, i % 3));
  for (const auto& face : faces) {
    std::vector<VI> corners;
    for (int v : face) corners.emplace_back(v);
    if (m.add_face(corners) == SurfaceMesh::null_face()) throw std::runtime_error("mesh_of: add_face failed");
  }
  return m;
}

// Tetrahedron on vertices offset..offset+3, outward orientation.
std::vector<std::vector<int>> tetra_faces(int offset) {
  return {{offset + 0, offset + 2, offset + 1},
          {offset + 0, offset + 1, offset + 3},
          {offset + 1, offset + 2, offset + 3},
          {offset + 0, offset + 3, offset + 2}};
}

TEST(ElementSites, SiteKindNames) {
  for (SiteKind k : {SiteKind::vertex, SiteKind::edge, SiteKind::face}) EXPECT_EQ(parse_site_kind(to_string(k)), k);
  EXPECT_EQ(to_string(SiteKind::edge), "edge");
  const std::string message = error_of([] { parse_site_kind("Faces"); });
  EXPECT_CONTAINS(message, "'Faces'");
  EXPECT_CONTAINS(message, "vertex, edge, face");
  EXPECT_THROW(parse_site_kind(""), mrf::Error);
}

TEST(ElementSites, EdgeOrderOfTwoTriangles) {
  // Faces (2, 0, 3) and (3, 0, 1): the edges are created out of sorted order.
  const SurfaceMesh m = mesh_of(4, {{2, 0, 3}, {3, 0, 1}});
  const std::vector<EdgePair> expected{{0, 1}, {0, 2}, {0, 3}, {1, 3}, {2, 3}};
  EXPECT_EQ(edge_vertex_pairs(m), expected);
  const auto edges = ordered_edges(m);
  ASSERT_EQ(edges.size(), 5u);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const std::uint32_t a = m.vertex(edges[i], 0).idx(), b = m.vertex(edges[i], 1).idx();
    EXPECT_EQ((EdgePair{std::min(a, b), std::max(a, b)}), expected[i]) << i;
  }

  EXPECT_EQ(site_count(m, SiteKind::vertex), 4u);
  EXPECT_EQ(site_count(m, SiteKind::edge), 5u);
  EXPECT_EQ(site_count(m, SiteKind::face), 2u);

  const mrf::SiteGraph g = site_graph(m, SiteKind::edge);
  ASSERT_EQ(g.size(), 5u);
  EXPECT_TRUE(g.pairs().empty());
  ASSERT_EQ(g.triples().size(), 2u);
  EXPECT_EQ(as_set(g.triples()[0]), (std::multiset<mrf::SiteIndex>{1, 2, 4}));  // 02, 03, 23
  EXPECT_EQ(as_set(g.triples()[1]), (std::multiset<mrf::SiteIndex>{0, 2, 3}));  // 01, 03, 13
  // The shared edge 0-3 (site 2) sees all four others; border edges see two.
  EXPECT_EQ(neighbours_of(g, 2), (std::set<mrf::SiteIndex>{0, 1, 3, 4}));
  for (mrf::SiteIndex s : {0u, 1u, 3u, 4u}) EXPECT_EQ(g.degree(s), 2u) << s;
  EXPECT_EQ(neighbours_of(g, 1), (std::set<mrf::SiteIndex>{2, 4}));

  const mrf::SiteGraph faces = site_graph(m, SiteKind::face);
  ASSERT_EQ(faces.size(), 2u);
  EXPECT_TRUE(faces.triples().empty());
  ASSERT_EQ(faces.pairs().size(), 1u);
  EXPECT_EQ(faces.pairs()[0], (mrf::Pair{0, 1}));
}

TEST(ElementSites, TetrahedronCliquesAndDegrees) {
  const SurfaceMesh m = mesh_of(4, tetra_faces(0));
  EXPECT_EQ(edge_vertex_pairs(m), (std::vector<EdgePair>{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}));
  const mrf::SiteGraph e = site_graph(m, SiteKind::edge);
  ASSERT_EQ(e.size(), 6u);
  EXPECT_EQ(e.triples().size(), 4u);  // one per triangle
  for (mrf::SiteIndex s = 0; s < 6; ++s) {
    EXPECT_EQ(e.degree(s), 4u) << s;       // every edge but the opposite one
    EXPECT_EQ(std::count_if(e.triples().begin(), e.triples().end(),
                            [&](const mrf::Triple& t) { return std::find(t.begin(), t.end(), s) != t.end(); }),
              2);  // its two triangles
    EXPECT_EQ(neighbours_of(e, s).count(5 - s), 0u) << "opposite edges are not neighbours";
  }
  // The triangle (0, 2, 1) has edges 01, 02, 12 = sites 0, 1, 3.
  EXPECT_EQ(as_set(e.triples()[0]), (std::multiset<mrf::SiteIndex>{0, 1, 3}));

  const mrf::SiteGraph f = site_graph(m, SiteKind::face);
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f.pairs().size(), 6u);
  for (mrf::SiteIndex s = 0; s < 4; ++s) EXPECT_EQ(f.degree(s), 3u);
  for (const auto& p : f.pairs()) EXPECT_LT(p[0], p[1]);
}

TEST(ElementSites, PolygonEdgesFormARing) {
  // Quad 0 1 2 3 and triangle 1 4 2; sorted edges 01 03 12 14 23 24.
  const SurfaceMesh m = mesh_of(5, {{0, 1, 2, 3}, {1, 4, 2}});
  EXPECT_EQ(edge_vertex_pairs(m), (std::vector<EdgePair>{{0, 1}, {0, 3}, {1, 2}, {1, 4}, {2, 3}, {2, 4}}));
  const mrf::SiteGraph g = site_graph(m, SiteKind::edge);
  ASSERT_EQ(g.triples().size(), 1u);
  EXPECT_EQ(as_set(g.triples()[0]), (std::multiset<mrf::SiteIndex>{2, 3, 5}));
  std::set<std::set<mrf::SiteIndex>> ring;
  for (const auto& p : g.pairs()) ring.insert(as_set(p));
  EXPECT_EQ(g.pairs().size(), 4u);
  EXPECT_EQ(ring, (std::set<std::set<mrf::SiteIndex>>{{0, 2}, {2, 4}, {4, 1}, {1, 0}}));
  // Opposite quad sides (01 and 23) are not neighbours.
  EXPECT_EQ(neighbours_of(g, 0), (std::set<mrf::SiteIndex>{1, 2}));
  // 1-2 lies in the quad ring (01, 23) and in the triangle (14, 24).
  EXPECT_EQ(neighbours_of(g, 2), (std::set<mrf::SiteIndex>{0, 3, 4, 5}));
}

TEST(ElementSites, FaceGraphOfClosedMesh) {
  const SurfaceMesh sphere = test_sphere(2, 1.0);  // 320 triangles, 480 edges
  const mrf::SiteGraph g = site_graph(sphere, SiteKind::face);
  ASSERT_EQ(g.size(), 320u);
  EXPECT_TRUE(g.triples().empty());
  EXPECT_EQ(g.pairs().size(), sphere.number_of_edges());
  for (const auto f : sphere.faces()) {
    const auto s = static_cast<mrf::SiteIndex>(f.idx());
    std::set<mrf::SiteIndex> across;
    for (const auto h : sphere.halfedges_around_face(sphere.halfedge(f)))
      across.insert(sphere.face(sphere.opposite(h)).idx());
    EXPECT_EQ(g.degree(s), 3u);
    EXPECT_EQ(neighbours_of(g, s), across);
  }
  const mrf::SiteGraph e = site_graph(sphere, SiteKind::edge);
  EXPECT_EQ(e.size(), 480u);
  EXPECT_EQ(e.triples().size(), 320u);
  for (mrf::SiteIndex s = 0; s < e.size(); ++s) EXPECT_EQ(e.degree(s), 4u);
  // The vertex kind is the vertex graph.
  EXPECT_EQ(site_graph(sphere, SiteKind::vertex).triples(), vertex_site_graph(sphere).triples());
}

TEST(ElementSites, GarbageIsRefused) {
  SurfaceMesh m = test_sphere(0, 1.0);
  m.remove_face(*m.faces().begin());
  for (SiteKind k : {SiteKind::vertex, SiteKind::edge, SiteKind::face}) {
    EXPECT_THROW(site_graph(m, k), mrf::Error);
    EXPECT_THROW(site_count(m, k), mrf::Error);
  }
  EXPECT_THROW(ordered_edges(m), mrf::Error);
  EXPECT_THROW(edge_vertex_pairs(m), mrf::Error);
}

TEST(ElementSites, FaceRegionsAreConnectedComponents) {
  // Two separate tetrahedra: two regions when labelled uniformly.
  std::vector<std::vector<int>> faces = tetra_faces(0);
  for (const auto& f : tetra_faces(4)) faces.push_back(f);
  const SurfaceMesh two = mesh_of(8, faces);
  const mrf::SiteGraph g = site_graph(two, SiteKind::face);
  EXPECT_EQ(mrf::find_regions(g, mrf::Labelling(8, 0)).count(), 2u);
  EXPECT_EQ(mrf::find_regions(site_graph(two, SiteKind::edge), mrf::Labelling(12, 0)).count(), 2u);
  // Faces that share only a vertex are not connected: two triangles on vertex 0.
  const SurfaceMesh bowtie = mesh_of(5, {{0, 1, 2}, {0, 3, 4}});
  EXPECT_EQ(mrf::find_regions(site_graph(bowtie, SiteKind::face), mrf::Labelling(2, 0)).count(), 2u);

  const MeshInput blobby = read_mesh(data_file("blobby_3cc.off"));
  const mrf::SiteGraph b = site_graph(blobby.mesh, SiteKind::face);
  const mrf::Regions r = mrf::find_regions(b, mrf::Labelling(b.size(), 0));
  EXPECT_EQ(r.count(), 3u);
  std::size_t total = 0;
  for (std::size_t s : r.sizes) total += s;
  EXPECT_EQ(total, blobby.mesh.number_of_faces());
}

// ---------------------------------------------------------------------------
// Planted partitions: truth = which side of the median x a site lies on;
// observation = truth + N(0, 1), so Δμ/σ = 1 and a per-site threshold can
// only reach Φ(0.5) ≈ 0.69. The MRF must clearly beat k-means.

double gaussian(mrf::SplitMix64& rng) {  // Box–Muller
  const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

double accuracy(const mrf::Labelling& labels, const std::vector<int>& truth) {
  std::size_t right = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) right += labels[i] == truth[i];
  return double(right) / double(truth.size());
}

struct Planted {
  double kmeans = 0, mrf = 0;
};

Planted planted_partition(const mrf::SiteGraph& graph, const std::vector<double>& x, mrf::Optimizer method,
                          const char* what) {
  std::vector<double> sorted = x;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  std::vector<int> truth(x.size());
  mrf::SplitMix64 rng(20080401);
  Eigen::MatrixXd y(static_cast<Eigen::Index>(x.size()), 1);
  for (std::size_t i = 0; i < x.size(); ++i) {
    truth[i] = x[i] > median;
    y(static_cast<Eigen::Index>(i), 0) = truth[i] + gaussian(rng);
  }
  mrf::LabelOptions options = mrf::LabelOptions::paper();  // with the Gaussian NLL, on one thread
  options.observation = mrf::ObservationEnergy::nll;
  options.optimizer.schedule.threads = 1;
  options.labels = 2;
  options.seed = 7;
  options.optimizer.method = method;
  const mrf::LabelResult result = mrf::label(graph, y, options);
  // k-means numbers labels by increasing centre: label 1 is the high side.
  const Planted p{accuracy(result.kmeans_labels, truth), accuracy(result.labels, truth)};
  std::printf("[planted %s sites, %s] %zu sites: k-means accuracy %.4f, MRF accuracy %.4f (beta %.3g, beta2 %.3g)\n",
              what, std::string(mrf::to_string(method)).c_str(), x.size(), p.kmeans, p.mrf,
              result.model.beta, result.model.beta2);
  return p;
}

TEST(ElementSites, PlantedPartitionOnFaces) {
  const MeshInput in = read_mesh(data_file("elephant.off"));
  std::vector<double> x;
  for (const auto f : in.mesh.faces()) {
    double sum = 0;
    for (const auto v : in.mesh.vertices_around_face(in.mesh.halfedge(f))) sum += in.mesh.point(v).x();
    x.push_back(sum / in.mesh.degree(f));
  }
  const mrf::SiteGraph g = site_graph(in.mesh, SiteKind::face);
  for (mrf::Optimizer method : {mrf::Optimizer::anneal, mrf::Optimizer::exact}) {
    const Planted p = planted_partition(g, x, method, "face");
    EXPECT_LT(p.kmeans, 0.8);
    EXPECT_GE(p.mrf, 0.9);
    EXPECT_GE(p.mrf, p.kmeans + 0.15);
  }
}

TEST(ElementSites, PlantedPartitionOnEdges) {
  const MeshInput in = read_mesh(data_file("elephant.off"));
  std::vector<double> x;
  for (const auto e : ordered_edges(in.mesh))
    x.push_back((in.mesh.point(in.mesh.vertex(e, 0)).x() + in.mesh.point(in.mesh.vertex(e, 1)).x()) / 2);
  const mrf::SiteGraph g = site_graph(in.mesh, SiteKind::edge);
  for (mrf::Optimizer method : {mrf::Optimizer::anneal, mrf::Optimizer::exact}) {
    const Planted p = planted_partition(g, x, method, "edge");
    EXPECT_LT(p.kmeans, 0.8);
    EXPECT_GE(p.mrf, 0.9);
    EXPECT_GE(p.mrf, p.kmeans + 0.15);
  }
}

}  // namespace
