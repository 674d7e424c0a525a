// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/site_graph.hpp>

#include <algorithm>
#include <set>
#include <map>
#include <thread>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include <mrf/error.hpp>

#include "test_support.hpp"

using namespace mrf;

namespace {
const NeighbourCliques* find_edge(const SiteGraph& g, SiteIndex s, SiteIndex t) {
  for (std::size_t k = 0; k < g.degree(s); ++k)
    if (g.neighbours(s)[k] == t) return &g.cliques_with(s)[k];
  return nullptr;
}

template <class T>
std::vector<T> copy(std::span<const T> a) {
  return {a.begin(), a.end()};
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
  // Sites 0 and 2 lie in both triangles: 2 + 1 + 1 over their neighbours.
  EXPECT_EQ(g.max_clique_sums().triples, 4u);
  EXPECT_EQ(g.max_clique_sums().pairs, 1u);
}

TEST(SiteGraph, NeighbourArraysAreSortedCompressedRows) {
  // 0-1-2 and 0-2-3 share edge 0-2; pair (3, 4).
  SiteGraph g(5, {{3, 4}}, {{0, 1, 2}, {2, 3, 0}});
  EXPECT_EQ(copy(g.neighbour_offsets()), (std::vector<std::uint32_t>{0, 3, 5, 8, 11, 12}));
  EXPECT_EQ(copy(g.neighbour_sites()), (std::vector<SiteIndex>{1, 2, 3, 0, 2, 0, 1, 3, 0, 2, 4, 3}));
  std::vector<std::pair<int, int>> cliques;  // (triples, pairs)
  for (const NeighbourCliques& c : g.neighbour_cliques()) cliques.push_back({c.triples, c.pairs});
  EXPECT_EQ(cliques, (std::vector<std::pair<int, int>>{
                         {1, 0}, {2, 0}, {1, 0}, {1, 0}, {1, 0}, {2, 0}, {1, 0}, {1, 0}, {1, 0}, {1, 0}, {0, 1}, {0, 1}}));
  // Rows are views into the whole arrays.
  for (SiteIndex s = 0; s < 5; ++s) {
    const std::uint32_t begin = g.neighbour_offsets()[s];
    EXPECT_EQ(g.neighbours(s).data(), g.neighbour_sites().data() + begin);
    EXPECT_EQ(g.cliques_with(s).data(), g.neighbour_cliques().data() + begin);
    EXPECT_EQ(g.neighbours(s).size(), g.degree(s));
    EXPECT_EQ(g.cliques_with(s).size(), g.degree(s));
  }
  // A graph without sites has one offset and no entries.
  const SiteGraph none;
  EXPECT_EQ(copy(none.neighbour_offsets()), std::vector<std::uint32_t>{0});
  EXPECT_TRUE(none.neighbour_sites().empty());
  EXPECT_TRUE(none.neighbour_cliques().empty());
  EXPECT_EQ(copy(SiteGraph(0, {}, {}).neighbour_offsets()), std::vector<std::uint32_t>{0});
}

TEST(SiteGraph, SiteWithoutCliquesHasNoNeighbours) {
  SiteGraph g(3, {}, {});
  for (SiteIndex s = 0; s < 3; ++s) EXPECT_EQ(g.degree(s), 0u);
  EXPECT_EQ(g.max_clique_sums().triples, 0u);
  EXPECT_EQ(g.max_clique_sums().pairs, 0u);
}

TEST(SiteGraph, TorusGridIsSixRegular) {
  const SiteGraph g = test::torus_grid(7, 5);
  for (SiteIndex s = 0; s < g.size(); ++s) {
    EXPECT_EQ(g.degree(s), 6u);
  }
}

// A graph of several chunks of sites, against a naive
// construction: per site, a map from each neighbour to its clique counts.
TEST(SiteGraph, LargeGraphMatchesANaiveConstruction) {
  const int w = 480, h = 400;  // 192,000 sites
  const std::vector<Triple> triangles = test::torus_grid_triangles(w, h);
  std::vector<Pair> pairs;
  for (SiteIndex s = 0; s + 7 < static_cast<SiteIndex>(w * h); s += 5) pairs.push_back({s, s + 7});
  const SiteGraph g(static_cast<std::size_t>(w) * h, pairs, triangles);
  // Built on several threads (in chunks of sites, each
  // thread writing its own range of sites): the
  // same arrays, entry for entry.
  for (int threads : {2, 3, 0}) {
    const SiteGraph p(static_cast<std::size_t>(w) * h, pairs, triangles, threads);
    EXPECT_EQ(copy(g.neighbour_offsets()), copy(p.neighbour_offsets())) << threads;
    EXPECT_EQ(copy(g.neighbour_sites()), copy(p.neighbour_sites())) << threads;
    const auto a = g.neighbour_cliques(), b = p.neighbour_cliques();
    ASSERT_EQ(a.size(), b.size()) << threads;
    std::size_t differ = 0;
    for (std::size_t e = 0; e < a.size(); ++e) differ += a[e].triples != b[e].triples || a[e].pairs != b[e].pairs;
    EXPECT_EQ(differ, 0u) << threads;
    EXPECT_EQ(p.max_clique_sums().triples, g.max_clique_sums().triples) << threads;
    EXPECT_EQ(p.max_clique_sums().pairs, g.max_clique_sums().pairs) << threads;
  }
  std::vector<std::map<SiteIndex, std::pair<int, int>>> expect(g.size());  // (triples, pairs)
  for (const Triple& t : triangles)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (a != b) ++expect[t[a]][t[b]].first;
  for (const Pair& p : pairs) ++expect[p[0]][p[1]].second, ++expect[p[1]][p[0]].second;
  std::size_t wrong = 0;
  std::uint64_t max_triples = 0, max_pairs = 0;
  for (SiteIndex s = 0; s < g.size(); ++s) {
    std::map<SiteIndex, std::pair<int, int>> got;
    for (std::size_t k = 0; k < g.degree(s); ++k)
      got[g.neighbours(s)[k]] = {g.cliques_with(s)[k].triples, g.cliques_with(s)[k].pairs};
    wrong += !std::ranges::is_sorted(g.neighbours(s));
    wrong += got != expect[s];
    std::uint64_t triples = 0, pairs = 0;
    for (const auto& [t, counts] : expect[s]) triples += counts.first, pairs += counts.second;
    max_triples = std::max(max_triples, triples), max_pairs = std::max(max_pairs, pairs);
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_EQ(g.max_clique_sums().triples, max_triples);
  EXPECT_EQ(g.max_clique_sums().pairs, max_pairs);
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

TEST(SiteGraph, ParallelBuildReportsTheFirstBadRow) {
  // Sites 0, 1 and, in a later chunk of sites, 90000, 90001 share 70,000
  // cliques each; every thread count names the first pair, as one thread does.
  std::vector<Pair> pairs(70000, Pair{0, 1});
  pairs.insert(pairs.end(), 70000, Pair{90000, 90001});
  for (int threads : {1, 2, 0}) {
    try {
      SiteGraph(100000, pairs, {}, threads);
      FAIL() << threads;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("sites 0 and 1 share more than 65535 cliques"), std::string::npos)
          << threads << ": " << e.what();
    }
  }
  EXPECT_THROW(SiteGraph(3, {}, {}, -1), Error);
}

TEST(SiteGraph, ParallelBuildReportsTheFirstBadClique) {
  // Cliques are checked in chunks on several threads; the message still names
  // the first bad one (here in the second chunk; the fourth is bad too).
  std::vector<Triple> triples(300000, Triple{0, 1, 2});
  triples[70000] = {0, 5, 9};
  triples[250000] = {3, 3, 4};
  for (int threads : {1, 2, 0}) {
    try {
      SiteGraph(9, {}, triples, threads);
      FAIL() << threads;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("3-site clique 70000: site 9 out of range"), std::string::npos)
          << threads << ": " << e.what();
    }
  }
}

TEST(SiteGraph, ColourClassesAreTheGreedyColouringInSiteOrderByDegree) {
  // A torus grid with extra long-range pairs (colours beyond the grid's own),
  // of more than 65,536 sites (two stretches of indices).
  const int w = 300, h = 240;
  std::vector<Pair> pairs;
  for (SiteIndex s = 0; s + 97 < static_cast<SiteIndex>(w * h); s += 13) pairs.push_back({s, s + 97});
  const SiteGraph g(static_cast<std::size_t>(w) * h, pairs, test::torus_grid_triangles(w, h));
  const ColourClasses& k = g.colour_classes();
  EXPECT_EQ(&k, &g.colour_classes());  // computed once
  ASSERT_GE(k.begin.size(), 2u);
  EXPECT_EQ(k.begin.front(), 0u);
  EXPECT_EQ(k.begin.back(), g.size());
  auto order_key = [&](SiteIndex s) {
    return std::tuple{s >> 16, std::min<std::size_t>(g.degree(s), 15), s};
  };
  std::vector<int> colour(g.size(), -1);
  for (std::size_t c = 0; c + 1 < k.begin.size(); ++c)
    for (std::size_t i = k.begin[c]; i < k.begin[c + 1]; ++i) {
      ASSERT_EQ(colour[k.sites[i]], -1) << "site listed twice";
      colour[k.sites[i]] = static_cast<int>(c);
      // Within a class: by stretch of 65,536 sites, by degree (15 and above alike), then by site.
      if (i > k.begin[c]) EXPECT_LT(order_key(k.sites[i - 1]), order_key(k.sites[i]));
    }
  // Greedy in site order: no neighbour shares a site's colour, and every
  // smaller colour is taken by a neighbour of smaller index.
  std::size_t wrong = 0;
  for (SiteIndex s = 0; s < g.size(); ++s) {
    std::vector<bool> below(static_cast<std::size_t>(colour[s]), false);
    for (const SiteIndex t : g.neighbours(s)) {
      wrong += colour[t] == colour[s];
      if (t < s && colour[t] < colour[s]) below[static_cast<std::size_t>(colour[t])] = true;
    }
    wrong += std::find(below.begin(), below.end(), false) != below.end();
  }
  EXPECT_EQ(wrong, 0u);
  // Copies share the classes; a graph without sites has one empty list.
  const SiteGraph copy = g;
  EXPECT_EQ(&copy.colour_classes(), &k);
  EXPECT_EQ(SiteGraph().colour_classes().begin, std::vector<std::size_t>{0});
}

TEST(SiteGraph, ColourClassesFromTwoThreadsAtOnce) {
  const SiteGraph g = test::torus_grid(300, 300);
  const ColourClasses* seen[2] = {nullptr, nullptr};
  {
    std::jthread a([&] { seen[0] = &g.colour_classes(); });
    std::jthread b([&] { seen[1] = &g.colour_classes(); });
  }
  EXPECT_EQ(seen[0], seen[1]);
  EXPECT_EQ(seen[0]->sites.size(), g.size());
}
