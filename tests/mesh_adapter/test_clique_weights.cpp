// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of mrf/mesh/clique_weights.hpp: the dihedral weights against
// hand-worked values, their place on meshes whose creases are known, and the
// contrast and file schemes through clique_weights.

#include <mrf/mesh/clique_weights.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include <mrf/contrast_weights.hpp>
#include <mrf/error.hpp>
#include <mrf/label.hpp>
#include <mrf/mesh/element_attribute.hpp>
#include <mrf/mesh/generate.hpp>
#include <mrf/mesh/read_mesh.hpp>

#include "temp_dir.hpp"
#include "test_support.hpp"

using namespace mrf::mesh;
using mrf::CliqueWeights;

namespace {

using VI = SurfaceMesh::Vertex_index;

// Two triangles A C B and A B D on the edge A = (0, 0, 0), B = (0, 1, 0); the
// first lies in z = 0 with normal +z, the second contains D.
SurfaceMesh hinge(const Point& d) {
  SurfaceMesh m;
  const VI a = m.add_vertex({0, 0, 0}), b = m.add_vertex({0, 1, 0}), c = m.add_vertex({1, 0, 0}), e = m.add_vertex(d);
  m.add_face(a, c, b);
  m.add_face(a, b, e);
  return m;
}

// Edges of length 1, 1, √2 in each triangle (AB shared): mean (3 + 2√2) / 5.
const double mean_length = (3 + 2 * std::sqrt(2.0)) / 5;

bool on_crease(const Point& p, double neck) { return std::abs(std::abs(p.z()) - neck / 2) < 1e-9; }

}  // namespace

TEST(DihedralWeights, ConcavityTermByHand) {
  EXPECT_DOUBLE_EQ(concavity(0.0), 1.0);
  EXPECT_DOUBLE_EQ(concavity(M_PI / 2), 1.0);                 // convex right angle
  EXPECT_NEAR(concavity(-M_PI / 2), std::exp(-3.0), 1e-15);   // concave right angle, θ₀ = π/6
  EXPECT_NEAR(concavity(-M_PI / 6), std::exp(-1.0), 1e-15);
  EXPECT_NEAR(concavity(-M_PI / 2, M_PI / 4), std::exp(-2.0), 1e-15);
}

TEST(DihedralWeights, RightAngleConcaveConvexAndFlatHinges) {
  struct Case {
    Point d;
    double c;  // the concavity term of AB
  };
  // D above z = 0 folds the second face up towards both normals: concave.
  for (const Case& k : {Case{{0, 0, 1}, std::exp(-3.0)}, Case{{0, 0, -1}, 1.0}, Case{{-1, 0, 0}, 1.0}}) {
    const SurfaceMesh m = hinge(k.d);
    const CliqueWeights face = dihedral_weights(m, SiteKind::face);
    ASSERT_EQ(face.pairs.size(), 1u);
    EXPECT_TRUE(face.triples.empty());
    EXPECT_NEAR(face.pairs[0], 1.0 / mean_length * k.c, 1e-12);
    // Both triangles have a corner (and an edge) on AB; perimeter 2 + √2.
    const double triangle = (2 + std::sqrt(2.0)) / 3 / mean_length * k.c;
    for (SiteKind kind : {SiteKind::vertex, SiteKind::edge}) {
      const CliqueWeights w = dihedral_weights(m, kind);
      EXPECT_TRUE(w.pairs.empty());
      ASSERT_EQ(w.triples.size(), 2u);
      EXPECT_NEAR(w.triples[0], triangle, 1e-12) << to_string(kind);
      EXPECT_NEAR(w.triples[1], triangle, 1e-12) << to_string(kind);
    }
  }
}

TEST(DihedralWeights, ConcaveExactlyWhereTheDihedralAttributeIsNegative) {
  MeshInput input{l_prism(2), {}, {}, "l_prism"};
  const Eigen::MatrixXd beta = element_attribute(input, SiteKind::edge, "dihedral");
  const std::vector<SurfaceMesh::Edge_index> edges = ordered_edges(input.mesh);
  // Edge sites of a triangle mesh: triple k is face k; its weight carries
  // exp(−3) when one of its edges has β = −π/2.
  const CliqueWeights w = dihedral_weights(input.mesh, SiteKind::edge);
  std::vector<double> beta_of(input.mesh.number_of_edges());
  for (std::size_t i = 0; i < edges.size(); ++i) beta_of[edges[i].idx()] = beta(static_cast<Eigen::Index>(i), 0);
  int concave_edges = 0;
  for (double b : beta_of) concave_edges += b < -1e-9;
  EXPECT_EQ(concave_edges, 2);  // n = 2 edges on the inner corner line
  for (const auto f : input.mesh.faces()) {
    bool concave = false;
    for (const auto h : input.mesh.halfedges_around_face(input.mesh.halfedge(f)))
      concave = concave || beta_of[input.mesh.edge(h).idx()] < -1e-9;
    EXPECT_EQ(w.triples[f.idx()] < 0.2, concave) << f.idx();
  }
}

TEST(DihedralWeights, LPrismFacePairsByHand) {
  const int n = 3;
  const SurfaceMesh m = l_prism(n);
  const mrf::SiteGraph g = site_graph(m, SiteKind::face);
  const CliqueWeights w = dihedral_weights(m, SiteKind::face);
  ASSERT_EQ(w.pairs.size(), g.pairs().size());
  // 28n² axis edges of 1/n and 14n² diagonals of √2/n: mean (2 + √2)/3n.
  const double axis = 3 / (2 + std::sqrt(2.0)), diagonal = std::sqrt(2.0) * axis;
  int inner = 0, other_axis = 0, diagonals = 0;
  for (std::size_t k = 0; k < w.pairs.size(); ++k) {
    // The shared vertices of the pair's faces.
    std::set<std::uint32_t> a, shared;
    for (const auto v : m.vertices_around_face(m.halfedge(SurfaceMesh::Face_index(g.pairs()[k][0])))) a.insert(v.idx());
    for (const auto v : m.vertices_around_face(m.halfedge(SurfaceMesh::Face_index(g.pairs()[k][1]))))
      if (a.count(v.idx())) shared.insert(v.idx());
    ASSERT_EQ(shared.size(), 2u);
    const Point p = m.point(VI(*shared.begin())), q = m.point(VI(*shared.rbegin()));
    const double length = std::sqrt(CGAL::squared_distance(p, q));
    const bool on_inner = std::abs(p.x() - 1) < 1e-12 && std::abs(p.y() - 1) < 1e-12 &&
                          std::abs(q.x() - 1) < 1e-12 && std::abs(q.y() - 1) < 1e-12;
    if (on_inner) {
      ++inner;
      EXPECT_NEAR(w.pairs[k], axis * std::exp(-3.0), 1e-12);
    } else if (length < 1.2 / n) {
      ++other_axis;
      EXPECT_NEAR(w.pairs[k], axis, 1e-12);
    } else {
      ++diagonals;
      EXPECT_NEAR(w.pairs[k], diagonal, 1e-12);
    }
  }
  EXPECT_EQ(inner, n);
  EXPECT_EQ(other_axis, 28 * n * n - n);
  EXPECT_EQ(diagonals, 14 * n * n);
}

TEST(DihedralWeights, DumbbellIsConcaveOnlyAtItsCreasesForEverySiteKind) {
  const double neck = 1.0;
  const SurfaceMesh m = dumbbell(1.0, 0.4, neck, 24, 8);
  const auto crease = [&](VI v) { return on_crease(m.point(v), neck); };
  // The concavity part of a weight: over the weight with θ₀ so large that c = 1
  // (the length factor alone is small near the poles).
  const auto concave_part = [&](SiteKind kind) {
    const CliqueWeights w = dihedral_weights(m, kind), flat = dihedral_weights(m, kind, 1e300);
    CliqueWeights out = w;
    for (std::size_t k = 0; k < w.pairs.size(); ++k) out.pairs[k] /= flat.pairs[k];
    for (std::size_t k = 0; k < w.triples.size(); ++k) out.triples[k] /= flat.triples[k];
    return out;
  };
  // face: the pair across a crease ring edge (both shared vertices on one ring)
  {
    const mrf::SiteGraph g = site_graph(m, SiteKind::face);
    const CliqueWeights w = concave_part(SiteKind::face);
    ASSERT_EQ(w.pairs.size(), g.pairs().size());
    int cheap = 0;
    for (std::size_t k = 0; k < w.pairs.size(); ++k) {
      std::set<std::uint32_t> a;
      int shared_on_crease = 0;
      for (const auto v : m.vertices_around_face(m.halfedge(SurfaceMesh::Face_index(g.pairs()[k][0])))) a.insert(v.idx());
      for (const auto v : m.vertices_around_face(m.halfedge(SurfaceMesh::Face_index(g.pairs()[k][1]))))
        shared_on_crease += a.count(v.idx()) && crease(v);
      EXPECT_EQ(w.pairs[k] < 0.5, shared_on_crease == 2) << k;
      cheap += w.pairs[k] < 0.5;
    }
    EXPECT_EQ(cheap, 2 * 24);
  }
  // vertex: a triangle with a corner on a crease ring
  {
    const mrf::SiteGraph g = site_graph(m, SiteKind::vertex);
    const CliqueWeights w = concave_part(SiteKind::vertex);
    ASSERT_EQ(w.triples.size(), g.triples().size());
    for (std::size_t k = 0; k < w.triples.size(); ++k) {
      const auto& t = g.triples()[k];
      const bool touches = crease(VI(t[0])) || crease(VI(t[1])) || crease(VI(t[2]));
      EXPECT_EQ(w.triples[k] < 0.5, touches) << k;
    }
  }
  // edge: a face with an edge on a crease ring
  {
    const mrf::SiteGraph g = site_graph(m, SiteKind::edge);
    const std::vector<SurfaceMesh::Edge_index> edges = ordered_edges(m);
    const CliqueWeights w = concave_part(SiteKind::edge);
    ASSERT_EQ(w.triples.size(), g.triples().size());
    for (std::size_t k = 0; k < w.triples.size(); ++k) {
      bool has_crease_edge = false;
      for (const mrf::SiteIndex s : g.triples()[k]) {
        const Point p = m.point(m.vertex(edges[s], 0)), q = m.point(m.vertex(edges[s], 1));
        has_crease_edge = has_crease_edge || (on_crease(p, neck) && on_crease(q, neck) && std::abs(p.z() - q.z()) < 1e-9);
      }
      EXPECT_EQ(w.triples[k] < 0.5, has_crease_edge) << k;
    }
  }
}

TEST(CliqueWeights, SchemesAndTheirChecks) {
  const SurfaceMesh m = l_prism(1);
  const mrf::SiteGraph g = site_graph(m, SiteKind::face);
  const Eigen::MatrixXd y = Eigen::VectorXd::LinSpaced(static_cast<Eigen::Index>(g.size()), 0.0, 1.0);
  const CliqueWeightResult uniform = clique_weights(m, SiteKind::face, g, y);
  EXPECT_TRUE(uniform.weights.pairs.empty() && uniform.weights.triples.empty());
  const CliqueWeightResult dihedral = clique_weights(m, SiteKind::face, g, y, {.scheme = WeightScheme::dihedral});
  EXPECT_EQ(dihedral.weights.pairs, dihedral_weights(m, SiteKind::face).pairs);
  const CliqueWeightResult contrast = clique_weights(m, SiteKind::face, g, y, {.scheme = WeightScheme::contrast});
  EXPECT_EQ(contrast.weights.pairs, mrf::contrast_weights(g, y).weights.pairs);
  EXPECT_GT(contrast.sigma, 0.0);
  mrf::test::TempDir dir;
  std::string text;
  for (std::size_t k = 0; k < g.pairs().size(); ++k) text += std::to_string(k) + "\n";
  const CliqueWeightResult file =
      clique_weights(m, SiteKind::face, g, y, {.scheme = WeightScheme::file, .file = dir.write("w.txt", text)});
  ASSERT_EQ(file.weights.pairs.size(), g.pairs().size());
  EXPECT_EQ(file.weights.pairs.back(), double(g.pairs().size() - 1));
  // A graph of another site kind, a bad angle.
  EXPECT_THROW(clique_weights(m, SiteKind::vertex, g, y, {.scheme = WeightScheme::dihedral}), mrf::Error);
  EXPECT_THROW(dihedral_weights(m, SiteKind::face, 0.0), mrf::Error);
  EXPECT_THROW(dihedral_weights(m, SiteKind::face, std::nan("")), mrf::Error);
}

TEST(CliqueWeights, FacePairsComeInTheOrderTheirEdgesFirstAppearInTheFile) {
  // The order a clique weight file follows for face sites: an interior edge's
  // pair where the edge is first a side (v_j, v_j+1) of a face, faces in file order.
  const std::string off = "OFF\n6 5 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n"
                          "3 0 1 4\n3 4 3 0\n3 1 2 5\n3 5 4 1\n3 0 4 3\n";
  mrf::test::TempDir dir;
  // The last face repeats the second one: skipped on reading.
  const MeshInput input = read_mesh(dir.write("strip.off", off));
  ASSERT_EQ(input.mesh.number_of_faces(), 4u);
  std::vector<std::array<std::uint32_t, 2>> first;  // vertex pairs in order of first appearance
  const std::vector<std::vector<std::uint32_t>> faces = {{0, 1, 4}, {4, 3, 0}, {1, 2, 5}, {5, 4, 1}};
  std::map<std::array<std::uint32_t, 2>, std::vector<mrf::SiteIndex>> faces_of;
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (std::size_t j = 0; j < 3; ++j) {
      const std::uint32_t a = faces[f][j], b = faces[f][(j + 1) % 3];
      const std::array<std::uint32_t, 2> key = {std::min(a, b), std::max(a, b)};
      if (!faces_of.count(key)) first.push_back(key);
      faces_of[key].push_back(static_cast<mrf::SiteIndex>(f));
    }
  std::vector<mrf::Pair> expected;
  for (const auto& key : first)
    if (faces_of[key].size() == 2) expected.push_back({faces_of[key][0], faces_of[key][1]});
  const mrf::SiteGraph g = site_graph(input.mesh, SiteKind::face);
  EXPECT_EQ(g.pairs(), expected);
}

namespace {

Point centroid(const SurfaceMesh& m, SurfaceMesh::Face_index f) {
  double x = 0, y = 0, z = 0, k = 0;
  for (const auto v : m.vertices_around_face(m.halfedge(f))) {
    x += m.point(v).x(), y += m.point(v).y(), z += m.point(v).z(), k += 1;
  }
  return {x / k, y / k, z / k};
}

// Two labels of the face sites of m with attribute value(centroid) + noise,
// β₂ fixed (so that only the weights differ between runs; the tests' 130 is
// strong enough to move a boundary, not so strong that one label takes all:
// both tests pass from about 110 to 160); returns, for each
// pair of faces with different labels, the midpoint of their centroids.
std::vector<Point> face_boundary(const SurfaceMesh& m, const std::function<double(const Point&)>& value,
                                 WeightScheme scheme, double beta2) {
  mrf::SiteGraph g = site_graph(m, SiteKind::face);
  Eigen::MatrixXd y(static_cast<Eigen::Index>(g.size()), 1);
  mrf::test::Normal normal(11);
  for (const auto f : m.faces()) y(f.idx(), 0) = value(centroid(m, f)) + 0.1 * normal();
  const CliqueWeightResult w = clique_weights(m, SiteKind::face, g, y, {.scheme = scheme});
  if (scheme != WeightScheme::uniform) g = g.with_weights(w.weights.pairs, w.weights.triples);
  mrf::LabelOptions o;
  o.labels = 2;
  o.estimation.beta2 = beta2;
  const mrf::LabelResult r = mrf::label(g, y, o);
  std::vector<Point> cut;
  for (const mrf::Pair& p : g.pairs())
    if (r.labels[p[0]] != r.labels[p[1]])
      cut.push_back(CGAL::midpoint(centroid(m, SurfaceMesh::Face_index(p[0])), centroid(m, SurfaceMesh::Face_index(p[1]))));
  return cut;
}

}  // namespace

TEST(WeightedLabelling, DihedralWeightsMoveADumbbellsBoundaryOntoACrease) {
  // 0 on one ball, 1 on the other, a ramp along the neck: the data alone put
  // the boundary in the middle of the neck, where every ring of the neck costs
  // the uniform prior the same; the dihedral weights make a crease ring cheap.
  const double neck = 1.0;
  const SurfaceMesh m = dumbbell(1.0, 0.4, neck, 24, 8);
  const auto value = [&](const Point& p) { return std::clamp(p.z() / neck + 0.5, 0.0, 1.0); };
  const std::vector<Point> uniform = face_boundary(m, value, WeightScheme::uniform, 130.0);
  const std::vector<Point> dihedral = face_boundary(m, value, WeightScheme::dihedral, 130.0);
  ASSERT_FALSE(uniform.empty());
  ASSERT_FALSE(dihedral.empty());
  for (const Point& p : uniform) EXPECT_LT(std::abs(p.z()), neck / 4) << p;
  for (const Point& p : dihedral) EXPECT_NEAR(std::abs(p.z()), neck / 2, 0.1) << p;
}

TEST(WeightedLabelling, DihedralWeightsMoveAnLPrismsBoundaryOntoItsInnerCorner) {
  // A ramp along x across the joint of the arm x in [1, 2]: the data put the
  // boundary near x = 1.3, where a cut across the arm costs the uniform prior
  // what it costs at x = 1; at x = 1 a quarter of it runs along the concave
  // inner corner, cheap with dihedral weights.
  const SurfaceMesh m = l_prism(10);
  const auto value = [](const Point& p) { return std::clamp((p.x() - 0.9) / 0.8, 0.0, 1.0); };
  const std::vector<Point> uniform = face_boundary(m, value, WeightScheme::uniform, 130.0);
  const std::vector<Point> dihedral = face_boundary(m, value, WeightScheme::dihedral, 130.0);
  ASSERT_FALSE(uniform.empty());
  ASSERT_FALSE(dihedral.empty());
  for (const Point& p : uniform) EXPECT_GT(p.x(), 1.15) << p;
  for (const Point& p : dihedral) EXPECT_NEAR(p.x(), 1.0, 0.06) << p;
}
