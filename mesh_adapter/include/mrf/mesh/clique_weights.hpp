// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file clique_weights.hpp
/// Per-clique weights of the site graph of a mesh (site_graph, element_sites.hpp),
/// from its geometry or its data, so that label boundaries follow concave
/// creases or jumps of the attribute rather than only the shortest path.
///
/// Dihedral weights. β(e) is the signed dihedral angle of mesh edge e, the
/// edge attribute "dihedral" (element_attribute.hpp): the turning angle
/// between the unit normals of its two faces, > 0 convex, < 0 concave, 0 flat
/// or on a border (outward-oriented faces). Its concavity term is
///     c(e) = exp(β(e) / θ₀)  if β(e) < 0 (concave),   c(e) = 1  otherwise,
/// θ₀ = concave_angle: 1 on flat and convex edges, e⁻¹ at a concave turn of
/// θ₀, e⁻³ ≈ 0.050 at a concave right angle with the default θ₀ = π/6. ℓ(e)
/// is the edge's length and ℓ̄ the mean length of all edges of the mesh. Then
///   face sites, the pair of the two faces of edge e:   w = ℓ(e)/ℓ̄ · c(e);
///   edge sites, the clique of the edges E of a face (its three edges for a
///     triangle, two consecutive ones for a polygon's pair):
///                                w = mean_{e∈E} ℓ(e)/ℓ̄ · min_{e∈E} c(e);
///   vertex sites, the triangle (a, b, c) of a face (fan of a polygon):
///                                w = (|ab| + |bc| + |ca|)/3ℓ̄ · min(c_a, c_b, c_c),
///     c_v the smallest c(e) of the edges at vertex v (1 for an isolated vertex).
/// The length factor makes the cost of a boundary its length, not its number
/// of cliques, and is about 1 on a regular mesh. Concave edges are cheap to cut
/// (the minima rule: people cut shapes along concave creases); flat and convex
/// ones cost the full weight. A face-site boundary runs along edges, so the
/// edge's own term is the weight. An edge-site boundary cuts the faces that
/// hold edges of both labels: with a crease's edges on one side these are the
/// faces along the crease, which have a crease edge, hence the minimum over
/// the face's edges. A vertex-site boundary leaves the crease's vertices on one
/// side, and the triangles it cuts touch the crease at one or two corners,
/// not always along an edge, hence the minimum over the edges at the corners.
/// ℓ̄ = 0 (every edge of length 0) counts as length factors of 1.

#include <array>
#include <numbers>
#include <string>

#include <Eigen/Core>

#include <mrf/clique_weights.hpp>
#include <mrf/enum_names.hpp>
#include <mrf/site_graph.hpp>
#include <mrf/mesh/element_sites.hpp>
#include <mrf/mesh/surface_mesh.hpp>

namespace mrf::mesh {

/// Where the clique weights come from.
enum class WeightScheme {
  uniform,   ///< every clique weighs 1 (the unweighted prior)
  dihedral,  ///< from the dihedral angles of the mesh (file comment)
  contrast,  ///< from the observations, mrf::contrast_weights
  file,      ///< read from a clique weight file, mrf::read_clique_weights
};

/// The names of the schemes other than file (which is given by its path).
inline constexpr std::array<EnumName<WeightScheme>, 3> weight_scheme_names{{
    {WeightScheme::uniform, "uniform", "every clique weighs 1"},
    {WeightScheme::dihedral, "dihedral", "concave edges cheap to cut"},
    {WeightScheme::contrast, "contrast", "cliques whose observations differ cheap to cut"},
}};

struct CliqueWeightOptions {
  /// How the weights are made.
  WeightScheme scheme = WeightScheme::uniform;
  /// dihedral: θ₀ in radians, the concave turning angle at which the
  /// concavity term is e⁻¹ (> 0; smaller makes concave edges cheaper).
  double concave_angle = std::numbers::pi / 6;
  /// contrast: σ; 0 = estimated from the observations (mrf::contrast_weights).
  double sigma = 0.0;
  /// file: the clique weight file, one weight per clique of the graph.
  std::string file;
};

struct CliqueWeightResult {
  /// One weight per clique of the graph, in its order; both lists empty for uniform.
  CliqueWeights weights;
  /// contrast: the σ used (0: constant observations, all weights 1).
  double sigma = 0.0;
};

/// The clique weights of graph = site_graph(mesh, kind) by options.scheme.
/// \param mesh          mesh without removed elements
/// \param kind          the site kind of graph
/// \param graph         site_graph(mesh, kind)
/// \param observations  #S by d, used by contrast only (may be empty otherwise)
/// \throws mrf::Error if graph's clique counts are not those of site_graph(mesh,
///         kind), concave_angle is not > 0 and finite, and as
///         mrf::contrast_weights and mrf::read_clique_weights
CliqueWeightResult clique_weights(const SurfaceMesh& mesh, SiteKind kind, const SiteGraph& graph,
                                  const Eigen::MatrixXd& observations, const CliqueWeightOptions& options = {});

/// The dihedral weights of the cliques of site_graph(mesh, kind), in its
/// order (file comment): for face sites only pairs, for vertex sites only
/// triples, for edge sites triples of triangles and pairs of polygons.
/// \throws mrf::Error on a mesh with removed elements, or concave_angle not > 0 and finite
CliqueWeights dihedral_weights(const SurfaceMesh& mesh, SiteKind kind, double concave_angle = std::numbers::pi / 6);

/// The concavity term c of an edge of signed dihedral angle beta: exp(beta /
/// concave_angle) for beta < 0, 1 otherwise.
double concavity(double beta, double concave_angle = std::numbers::pi / 6);

}  // namespace mrf::mesh
