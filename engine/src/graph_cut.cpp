// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/graph_cut.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>

#include <mrf/error.hpp>

#include "clique_relations.hpp"
#include "huge_pages.hpp"

namespace mrf {
namespace {

// The flow network of a binary energy Σ_s E_s(b_s) + Σ E_st(b_s, b_t) on the
// site graph, b ∈ {0, 1}, with submodular pair terms: one s–t cut minimises
// it, b_s = 0 on the source side. Its topology (sites, source, sink; every
// site linked to both terminals; both directions of every neighbour pair) is
// built once per optimizer run in a compressed sparse row graph and only the
// capacities change between cuts: building an adjacency list per cut, with a
// heap allocation per vertex, cost more than the max-flow itself.
class FlowNetwork {
 public:
  using Graph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, boost::no_property,
                                                   boost::no_property, SiteIndex, std::uint32_t>;
  using Vertex = boost::graph_traits<Graph>::vertex_descriptor;
  using Edge = boost::graph_traits<Graph>::edge_descriptor;

  explicit FlowNetwork(const SiteGraph& sites) : n_(sites.size()) {
    const std::size_t neighbour_edges = sites.neighbour_sites().size();
    if (2 * n_ + n_ + neighbour_edges + 2 >= std::numeric_limits<std::uint32_t>::max() / 2)
      throw Error("graph too large for the cut-based optimizers");
    // Rows in vertex order: site s → [source, sink, its neighbours in
    // SiteGraph order]; the source → every site; the sink → every site.
    // Boost's sorted-edges constructor reads them once from Rows, which
    // computes each edge as it goes: no edge list of 8 bytes per edge.
    const Vertex source = static_cast<Vertex>(n_), sink = source + 1;
    const std::size_t m = 4 * n_ + neighbour_edges;
    graph_ = Graph(boost::edges_are_sorted, Rows(sites, 0), Rows(sites, n_ + 2),
                   static_cast<Graph::vertices_size_type>(n_ + 2), static_cast<Graph::edges_size_type>(m));
    row_.resize(n_ + 1);
    for (SiteIndex s = 0; s <= n_; ++s) row_[s] = sites.neighbour_offsets()[s] + 2 * s;

    // Edge k of the rows above is edge index k of the graph.
    reverse_.resize(m);
    std::vector<std::uint32_t> smaller_seen(n_, 0);
    for (SiteIndex s = 0; s < n_; ++s) {
      const std::uint32_t to_source = row_[s], to_sink = row_[s] + 1;
      const std::uint32_t from_source = row_[n_] + s, from_sink = row_[n_] + static_cast<std::uint32_t>(n_) + s;
      reverse_[to_source] = Edge(source, from_source);
      reverse_[from_source] = Edge(s, to_source);
      reverse_[to_sink] = Edge(sink, from_sink);
      reverse_[from_sink] = Edge(s, to_sink);
      // Neighbour rows are sorted by target and the graph is symmetric: for
      // each t, the sites s < t reach it in increasing order, which is their
      // order in t's row, so a counter per site finds every reverse edge.
      const auto neighbours = sites.neighbours(s);
      for (std::uint32_t j = 0; j < neighbours.size(); ++j) {
        const SiteIndex t = neighbours[j];
        if (t < s) continue;  // paired when t was s
        const std::uint32_t k = row_[s] + 2 + j, r = row_[t] + 2 + smaller_seen[t]++;
        reverse_[k] = Edge(t, r);
        reverse_[r] = Edge(s, k);
      }
    }
    capacity_.resize(m);
    residual_.resize(m);
    colour_.resize(n_ + 2);
    distance_.resize(n_ + 2);
    predecessor_.resize(n_ + 2);
    cost0_.resize(n_);
    cost1_.resize(n_);
  }

  // Starts a new energy: all terms zero.
  void clear() {
    std::fill(capacity_.begin(), capacity_.end(), 0.0);
    std::fill(cost0_.begin(), cost0_.end(), 0.0);
    std::fill(cost1_.begin(), cost1_.end(), 0.0);
  }

  void add_unary(SiteIndex s, double e0, double e1) {
    cost0_[s] += e0;
    cost1_[s] += e1;
  }

  // The k-th neighbour edge of s (in SiteGraph order), to t, with
  // E(0,0) = a, E(0,1) = b, E(1,0) = c, E(1,1) = d and b + c ≥ a + d:
  // E = a + (c − a) b_s + (d − c) b_t + (b + c − a − d) (1 − b_s) b_t.
  void add_pair(SiteIndex s, std::uint32_t k, SiteIndex t, double a, double b, double c, double d) {
    cost1_[s] += c - a;
    cost1_[t] += d - c;
    const double w = b + c - a - d;
    if (w > 0.0) capacity_[row_[s] + 2 + k] += w;  // cut when b_s = 0, b_t = 1
  }

  // Returns b (true = label 1).
  std::vector<bool> solve() {
    for (SiteIndex s = 0; s < n_; ++s) {
      // Paying cost1 means s is on the sink side: edge source → s is cut.
      const double m = std::min(cost0_[s], cost1_[s]);
      capacity_[row_[n_] + s] = cost1_[s] - m;
      capacity_[row_[s] + 1] = cost0_[s] - m;
    }
    const auto edge_index = boost::get(boost::edge_index, graph_);
    const auto vertex_index = boost::get(boost::vertex_index, graph_);
    auto colour = boost::make_iterator_property_map(colour_.begin(), vertex_index);
    const Vertex source = static_cast<Vertex>(n_), sink = source + 1;
    boost::boykov_kolmogorov_max_flow(graph_, boost::make_iterator_property_map(capacity_.begin(), edge_index),
                                      boost::make_iterator_property_map(residual_.begin(), edge_index),
                                      boost::make_iterator_property_map(reverse_.begin(), edge_index),
                                      boost::make_iterator_property_map(predecessor_.begin(), vertex_index), colour,
                                      boost::make_iterator_property_map(distance_.begin(), vertex_index), vertex_index,
                                      source, sink);
    // The source side is what the source tree reaches in the residual graph.
    const auto source_colour = boost::get(colour, source);
    std::vector<bool> b(n_);
    for (SiteIndex s = 0; s < n_; ++s) b[s] = boost::get(colour, s) != source_colour;
    return b;
  }

 private:
  // The edges of the rows, in order, as (source vertex, target vertex): an
  // input iterator for Boost's sorted-edges constructor. Position (v, i) is
  // entry i of row v; the end is (n + 2, 0).
  class Rows {
   public:
    using iterator_category = std::input_iterator_tag;
    using value_type = std::pair<Vertex, Vertex>;
    using difference_type = std::ptrdiff_t;
    using pointer = const value_type*;
    using reference = const value_type&;

    Rows(const SiteGraph& sites, std::size_t v) : sites_(&sites), n_(sites.size()), v_(v) { settle(); }
    reference operator*() const { return edge_; }
    pointer operator->() const { return &edge_; }
    Rows& operator++() {
      ++i_;
      settle();
      return *this;
    }
    Rows operator++(int) {
      Rows old = *this;
      ++*this;
      return old;
    }
    bool operator==(const Rows& o) const { return v_ == o.v_ && i_ == o.i_; }

   private:
    std::size_t length(std::size_t v) const { return v < n_ ? 2 + sites_->degree(static_cast<SiteIndex>(v)) : n_; }
    // Moves past ended rows and sets edge_ to the edge at (v_, i_).
    void settle() {
      while (v_ < n_ + 2 && i_ == length(v_)) ++v_, i_ = 0;
      if (v_ == n_ + 2) return;
      const Vertex v = static_cast<Vertex>(v_);
      if (v_ >= n_)
        edge_ = {v, static_cast<Vertex>(i_)};
      else if (i_ < 2)
        edge_ = {v, static_cast<Vertex>(n_ + i_)};  // source, sink
      else
        edge_ = {v, sites_->neighbours(v)[i_ - 2]};
    }
    const SiteGraph* sites_;
    std::size_t n_, v_, i_ = 0;
    value_type edge_{};
  };

  std::size_t n_;
  Graph graph_;
  std::vector<std::uint32_t> row_;  // n + 1: first edge of each site's row; row_[n] = the source's
  detail::HugeVector<Edge> reverse_;  // the edge arrays: huge pages
  std::vector<Edge> predecessor_;
  detail::HugeVector<double> capacity_, residual_;
  std::vector<boost::default_color_type> colour_;
  std::vector<long> distance_;
  std::vector<double> cost0_, cost1_;
};

// Calls f(s, k, t, w_st) once per unordered neighbour pair s < t, k the
// position of t among the neighbours of s, w_st = 2 (β T_st + β₂ P_st) with
// T_st, P_st the (weighted) multiplicities of the relation: −w_st δ(x_s, x_t)
// is the relation's part of U. A relation of weight 0 gives w_st = 0, an edge
// of capacity 0.
template <class F>
void for_each_pair(const Energy& energy, F&& f) {
  const SiteGraph& g = energy.graph();
  detail::with_relations(g, [&](const auto* relations) {
    for (SiteIndex s = 0; s < g.size(); ++s) {
      const auto neighbours = g.neighbours(s);
      const auto* cliques = relations + g.neighbour_offsets()[s];
      for (std::uint32_t k = 0; k < neighbours.size(); ++k) {
        const SiteIndex t = neighbours[k];
        if (t <= s) continue;
        f(s, k, t, 2.0 * (energy.beta() * cliques[k].triples + energy.beta2() * cliques[k].pairs));
      }
    }
  });
}

}  // namespace

void check_cut_representable(const Energy& energy) {
  if (energy.beta() < 0.0 || energy.beta2() < 0.0)
    throw Error("the cut-based optimizers need beta >= 0 and beta2 >= 0 (attractive Potts cliques); got beta = " +
                std::to_string(energy.beta()) + ", beta2 = " + std::to_string(energy.beta2()));
}

OptimizeResult minimize_exact(const Energy& energy) {
  check_cut_representable(energy);
  const int C = energy.labels();
  if (C > 2)
    throw Error("the exact optimizer handles C <= 2 labels (got " + std::to_string(C) + "); use expansion");
  const std::size_t n = energy.graph().size();
  OptimizeResult result;
  result.labels.assign(n, 0);
  if (C == 2) {
    FlowNetwork cut(energy.graph());
    cut.clear();
    for (SiteIndex s = 0; s < n; ++s) cut.add_unary(s, energy.unary(s, 0), energy.unary(s, 1));
    // −w δ(x_s, x_t) = w [x_s ≠ x_t] − w; the constant does not move the minimum.
    for_each_pair(energy, [&](SiteIndex s, std::uint32_t k, SiteIndex t, double w) {
      cut.add_pair(s, k, t, 0.0, w, w, 0.0);
    });
    const std::vector<bool> b = cut.solve();
    for (std::size_t s = 0; s < n; ++s) result.labels[s] = b[s] ? 1 : 0;
  }
  result.energy = energy.total(result.labels);
  result.trace = {result.energy};
  result.sweeps = 1;
  return result;
}

OptimizeResult alpha_expansion(const Energy& energy, Labelling x, const ExpansionOptions& o) {
  check_cut_representable(energy);
  energy.check(x);
  const std::size_t n = energy.graph().size();
  const int C = energy.labels();
  OptimizeResult result;
  double current = energy.total(x);
  FlowNetwork cut(energy.graph());
  // An α-expansion of x from which no α-move improves stays so until x
  // changes, and so does its own result (every α-move from it is an α-move
  // from the x it came from): such a cut is skipped, which saves the last
  // cycle's C cuts that only confirm the local optimum.
  std::vector<std::size_t> tried_at(static_cast<std::size_t>(C), SIZE_MAX);  // x's version at alpha's last cut
  std::size_t version = 0;
  for (int cycle = 1; cycle <= o.max_cycles; ++cycle) {
    bool improved = false;
    std::size_t changes = 0;
    for (int alpha = 0; alpha < C; ++alpha) {
      if (tried_at[alpha] == version) continue;
      // b_s = 1: s takes alpha; b_s = 0: s keeps x_s.
      cut.clear();
      for (SiteIndex s = 0; s < n; ++s) cut.add_unary(s, energy.unary(s, x[s]), energy.unary(s, static_cast<Label>(alpha)));
      for_each_pair(energy, [&](SiteIndex s, std::uint32_t k, SiteIndex t, double w) {
        const int a = x[s], b = x[t];
        cut.add_pair(s, k, t, -w * (a == b), -w * (a == alpha), -w * (alpha == b), -w);
      });
      const std::vector<bool> move = cut.solve();
      Labelling y = x;
      for (std::size_t s = 0; s < n; ++s)
        if (move[s]) y[s] = static_cast<Label>(alpha);
      const double e = energy.total(y);
      // Accept strict improvements only: guards against rounding in the flow.
      if (e < current - 1e-12 * std::max(1.0, std::abs(current))) {
        for (std::size_t s = 0; s < n; ++s) changes += x[s] != y[s];
        x.swap(y);
        current = e;
        improved = true;
        ++version;
      }
      tried_at[alpha] = version;
    }
    result.trace.push_back(current);
    result.sweeps = cycle;
    if (o.on_sweep && !o.on_sweep(SweepInfo{cycle, o.max_cycles, 0.0, current, changes, &x})) {
      result.stopped = true;
      break;
    }
    if (!improved) break;
  }
  result.energy = energy.total(x);
  result.labels = std::move(x);
  return result;
}

}  // namespace mrf
