// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file contrast_weights.hpp
/// Contrast-sensitive clique weights: cliques whose sites' observations differ
/// much are cheap to cut, so that label boundaries follow jumps of the data.

#include <Eigen/Core>

#include <mrf/clique_weights.hpp>
#include <mrf/site_graph.hpp>

namespace mrf {

struct ContrastWeightOptions {
  /// The contrast scale σ (in units of the observations); 0 = estimated from
  /// the data, σ² = the mean of ‖y_s − y_t‖² over the site pairs of the cliques.
  double sigma = 0.0;
};

struct ContrastWeightResult {
  CliqueWeights weights;  ///< one weight in (0, 1] per clique of the graph (both lists filled)
  double sigma = 0.0;     ///< the σ used; 0 when every pair has equal observations (all weights 1)
};

/// Contrast weights of every clique of graph, from the observations y:
///   pair {s, t}:       w = exp(−‖y_s − y_t‖² / 2σ²)
///   triple {s, t, u}:  w = the smallest of its three pairs' weights,
///                      exp(−max(d²_st, d²_tu, d²_su) / 2σ²)
/// ‖·‖ the Euclidean norm over the d columns. A triple is as cheap to cut as
/// its most contrasted pair: a boundary between labels that runs through a
/// triangle separates one corner from the other two, across two of its pairs,
/// and follows the jump when either of them spans it.
/// With options.sigma = 0, σ² = mean of ‖y_s − y_t‖² over the site pairs of
/// all cliques (each pair of a 2-site clique, the three pairs of each 3-site
/// clique; a pair counted once per clique that holds it): a pair at the mean
/// squared difference weighs e^(−1/2), a jump of many such differences about
/// 0 (the choice of Boykov & Jolly's and GrabCut's contrast term). When that
/// mean is 0 (constant observations, or no cliques) every weight is 1.
/// \param graph         n-site graph
/// \param observations  n by d, finite
/// \throws mrf::Error if observations has other than n rows or no column, a
///         value is not finite, or options.sigma is < 0 or not finite
ContrastWeightResult contrast_weights(const SiteGraph& graph, const Eigen::MatrixXd& observations,
                                      const ContrastWeightOptions& options = {});

}  // namespace mrf
