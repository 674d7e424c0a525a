#include <mrf/site_graph.hpp>

#include <gtest/gtest.h>

#include <mrf/error.hpp>

#include "test_support.hpp"

using namespace mrf;

namespace {
const NeighbourCliques* find_edge(const SiteGraph& g, SiteIndex s, SiteIndex t) {
  const auto& ng = g.neighbours();
  for (auto e : boost::make_iterator_range(boost::out_edges(s, ng)))
    if (boost::target(e, ng) == t) return &ng[e];
  return nullptr;
}
}  // namespace

TEST(SiteGraph, TwoTrianglesShareAnEdge) {
  // 0-1-2 and 0-2-3 share edge 0-2; site 4 is isolated; pair (3, 4) links it.
  SiteGraph g(5, {{3, 4}}, {{0, 1, 2}, {2, 3, 0}});
  EXPECT_EQ(g.size(), 5u);
  EXPECT_EQ(g.degree(0), 3u);
  EXPECT_EQ(g.degree(1), 2u);
  EXPECT_EQ(g.degree(3), 3u);
  EXPECT_EQ(g.degree(4), 1u);
  ASSERT_NE(find_edge(g, 0, 2), nullptr);
  EXPECT_EQ(find_edge(g, 0, 2)->triples, 2);
  EXPECT_EQ(find_edge(g, 2, 0)->triples, 2);
  EXPECT_EQ(find_edge(g, 0, 1)->triples, 1);
  EXPECT_EQ(find_edge(g, 3, 4)->pairs, 1);
  EXPECT_EQ(find_edge(g, 3, 4)->triples, 0);
  EXPECT_EQ(find_edge(g, 1, 3), nullptr);
  EXPECT_EQ(g.triples_of(0).size(), 2u);
  EXPECT_EQ(g.triples_of(1).size(), 1u);
  EXPECT_EQ(g.pairs_of(4).size(), 1u);
  EXPECT_EQ(g.triples_of(4).size(), 0u);
  for (std::uint32_t c : g.triples_of(2)) {
    const Triple& t = g.triples()[c];
    EXPECT_TRUE(t[0] == 2 || t[1] == 2 || t[2] == 2);
  }
}

TEST(SiteGraph, SiteWithoutCliquesHasNoNeighbours) {
  SiteGraph g(3, {}, {});
  for (SiteIndex s = 0; s < 3; ++s) EXPECT_EQ(g.degree(s), 0u);
}

TEST(SiteGraph, TorusGridIsSixRegular) {
  const SiteGraph g = test::torus_grid(7, 5);
  for (SiteIndex s = 0; s < g.size(); ++s) {
    EXPECT_EQ(g.degree(s), 6u);
    EXPECT_EQ(g.triples_of(s).size(), 6u);
  }
}

// Large graphs are built on several threads, in contiguous ranges of sites:
// the neighbour graph must not depend on how many.
TEST(SiteGraph, ThreadCountDoesNotChangeTheNeighbourGraph) {
  const int w = 480, h = 400;  // 192,000 sites: above the one-thread limit
  std::vector<Triple> triangles = test::torus_grid_triangles(w, h);
  std::vector<Pair> pairs;
  for (SiteIndex s = 0; s + 7 < static_cast<SiteIndex>(w * h); s += 5) pairs.push_back({s, s + 7});
  const SiteGraph one(static_cast<std::size_t>(w) * h, pairs, triangles, 1);
  for (unsigned threads : {2u, 3u, 0u}) {
    const SiteGraph many(static_cast<std::size_t>(w) * h, pairs, triangles, threads);
    const NeighbourGraph& a = one.neighbours();
    const NeighbourGraph& b = many.neighbours();
    ASSERT_EQ(boost::num_edges(a), boost::num_edges(b)) << threads;
    EXPECT_EQ(a.m_forward.m_rowstart, b.m_forward.m_rowstart) << threads;
    EXPECT_EQ(a.m_forward.m_column, b.m_forward.m_column) << threads;
    std::size_t differing = 0;
    for (std::size_t e = 0; e < boost::num_edges(a); ++e) {
      const NeighbourCliques& x = a.m_forward.m_edge_properties[e];
      const NeighbourCliques& y = b.m_forward.m_edge_properties[e];
      differing += x.triples != y.triples || x.pairs != y.pairs;
    }
    EXPECT_EQ(differing, 0u) << threads;
  }
  // And the graph is the expected one: every site has its 6 grid neighbours,
  // plus the extra pairs.
  std::size_t degree_sum = 0;
  for (SiteIndex s = 0; s < one.size(); ++s) degree_sum += one.degree(s);
  EXPECT_EQ(degree_sum, 6u * w * h + 2 * pairs.size());
}

TEST(SiteGraph, RejectsBadCliquesNamingThem) {
  try {
    SiteGraph(3, {}, {{0, 1, 2}, {0, 1, 3}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("clique 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
  try {
    SiteGraph(3, {{1, 1}}, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("repeated"), std::string::npos) << e.what();
  }
}
