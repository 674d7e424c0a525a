// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mesh/clique_weights.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include <mrf/contrast_weights.hpp>
#include <mrf/error.hpp>
#include <mrf/format.hpp>

#include "dihedral_angles.hpp"

namespace mrf::mesh {
namespace {

using FI = SurfaceMesh::Face_index;

// Per edge (Edge_index order): its length and its concavity term.
struct EdgeTerms {
  std::vector<double> length, concavity;
  double mean_length = 0.0;
};

EdgeTerms edge_terms(const SurfaceMesh& mesh, double concave_angle) {
  const std::vector<double> angle = detail::signed_dihedral_angles(mesh);
  EdgeTerms t{detail::edge_lengths(mesh), std::vector<double>(angle.size())};
  for (std::size_t e = 0; e < angle.size(); ++e) t.concavity[e] = concavity(angle[e], concave_angle);
  if (!t.length.empty())
    t.mean_length = std::accumulate(t.length.begin(), t.length.end(), 0.0) / static_cast<double>(t.length.size());
  return t;
}

void check_angle(double concave_angle) {
  if (!(concave_angle > 0) || !std::isfinite(concave_angle))
    throw Error("dihedral weights: the concave angle " + format_number(concave_angle) +
                " is not a finite number > 0");
}

}  // namespace

double concavity(double beta, double concave_angle) {
  return beta < 0 ? std::exp(beta / concave_angle) : 1.0;
}

CliqueWeights dihedral_weights(const SurfaceMesh& mesh, SiteKind kind, double concave_angle) {
  check_angle(concave_angle);
  if (mesh.has_garbage())
    throw Error("dihedral_weights: the mesh has removed elements; call collect_garbage() first");
  const EdgeTerms t = edge_terms(mesh, concave_angle);
  const double scale = t.mean_length > 0 ? 1.0 / t.mean_length : 1.0;
  CliqueWeights w;
  // Each loop visits the cliques in the order site_graph lists them.
  if (kind == SiteKind::face) {
    for (const auto e : mesh.edges()) {
      if (mesh.is_border(e)) continue;
      if (mesh.face(mesh.halfedge(e, 0)) == mesh.face(mesh.halfedge(e, 1))) continue;
      w.pairs.push_back(t.length[e.idx()] * scale * t.concavity[e.idx()]);
    }
    return w;
  }
  if (kind == SiteKind::edge) {
    std::vector<std::size_t> ring;
    for (const FI f : mesh.faces()) {
      ring.clear();
      for (const auto h : mesh.halfedges_around_face(mesh.halfedge(f))) ring.push_back(mesh.edge(h).idx());
      if (ring.size() == 3) {
        const auto [a, b, c] = std::array{ring[0], ring[1], ring[2]};
        w.triples.push_back((t.length[a] + t.length[b] + t.length[c]) / 3 * scale *
                            std::min({t.concavity[a], t.concavity[b], t.concavity[c]}));
        continue;
      }
      for (std::size_t j = 0; j < ring.size(); ++j) {
        const std::size_t a = ring[j], b = ring[(j + 1) % ring.size()];
        if (a != b)
          w.pairs.push_back((t.length[a] + t.length[b]) / 2 * scale * std::min(t.concavity[a], t.concavity[b]));
      }
    }
    return w;
  }
  // Vertex sites: the smallest concavity term at each vertex, then the fan triangles.
  std::vector<double> corner(mesh.number_of_vertices(), 1.0);
  for (const auto e : mesh.edges())
    for (int k = 0; k < 2; ++k) {
      double& c = corner[mesh.vertex(e, k).idx()];
      c = std::min(c, t.concavity[e.idx()]);
    }
  const auto distance = [&](SurfaceMesh::Vertex_index a, SurfaceMesh::Vertex_index b) {
    return std::sqrt(CGAL::squared_distance(mesh.point(a), mesh.point(b)));
  };
  std::vector<SurfaceMesh::Vertex_index> ring;
  for (const FI f : mesh.faces()) {
    ring.clear();
    for (const auto v : mesh.vertices_around_face(mesh.halfedge(f))) ring.push_back(v);
    for (std::size_t k = 1; k + 1 < ring.size(); ++k) {
      const auto a = ring[0], b = ring[k], c = ring[k + 1];
      w.triples.push_back((distance(a, b) + distance(b, c) + distance(c, a)) / 3 * scale *
                          std::min({corner[a.idx()], corner[b.idx()], corner[c.idx()]}));
    }
  }
  return w;
}

CliqueWeightResult clique_weights(const SurfaceMesh& mesh, SiteKind kind, const SiteGraph& graph,
                                  const Eigen::MatrixXd& observations, const CliqueWeightOptions& options) {
  CliqueWeightResult out;
  switch (options.scheme) {
    case WeightScheme::uniform: return out;
    case WeightScheme::dihedral: out.weights = dihedral_weights(mesh, kind, options.concave_angle); break;
    case WeightScheme::contrast: {
      ContrastWeightResult c = contrast_weights(graph, observations, {.sigma = options.sigma});
      out.weights = std::move(c.weights);
      out.sigma = c.sigma;
      break;
    }
    case WeightScheme::file: out.weights = read_clique_weights(options.file, graph); break;
  }
  if (out.weights.pairs.size() != graph.pairs().size() || out.weights.triples.size() != graph.triples().size())
    throw Error("clique_weights: the graph has " + std::to_string(graph.pairs().size()) + " 2-site and " +
                std::to_string(graph.triples().size()) + " 3-site cliques, not those of the " +
                std::string(to_string(kind)) + " sites of the mesh");
  return out;
}

}  // namespace mrf::mesh
