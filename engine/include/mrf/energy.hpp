// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file energy.hpp
/// The posterior energy U(x) of a Model on a SiteGraph, evaluated in full and
/// as the local change Δ that optimizers use.

#include <vector>

#include <Eigen/Core>

#include <mrf/labelling.hpp>
#include <mrf/model.hpp>
#include <mrf/site_graph.hpp>

namespace mrf {

/// A model bound to a graph and its observations, ready for optimisation.
///
/// U(x) = Σ_s [α_{x_s} + E_obs(y_s | x_s)] + β Σ_{3-cliques c} w_c γ(c) + β₂ Σ_{2-cliques c} w_c γ(c)
/// (model.hpp), w_c the graph's clique weights. The unary part α_l + E_obs(y_s | l)
/// is tabulated once (n by C). The clique part of a site's local energy is read
/// from the neighbour graph: the terms of w_c γ(c) that involve site s are
/// −2 w_c δ(x_s, x_t) for each other site t of each clique, so for s they sum to
/// −2 Σ_t (β·T_st + β₂·P_st) δ(x_s, x_t), with T_st, P_st the numbers of 3- and
/// 2-site cliques containing s and t (NeighbourCliques), or on a weighted graph
/// the sums of their weights (NeighbourWeights). The graph must outlive the Energy.
class Energy {
 public:
  /// \param graph        n sites
  /// \param model        C labels; gaussians empty or C entries of dimension d
  /// \param observations n by d matrix (ignored when model.gaussians is empty)
  /// \param threads      threads for the table (0 = all cores); the same table for any number
  /// \throws mrf::Error on mismatched sizes or a non positive definite covariance
  Energy(const SiteGraph& graph, const Model& model, const Eigen::MatrixXd& observations, int threads = 1);

  const SiteGraph& graph() const { return *graph_; }
  int labels() const { return labels_; }
  double beta() const { return beta_; }
  double beta2() const { return beta2_; }

  /// α_l + E_obs(y_s | l).
  double unary(SiteIndex s, Label l) const { return unary_[static_cast<std::size_t>(s) * labels_ + l]; }
  /// The C unary costs of site s, contiguous.
  const double* unary_row(SiteIndex s) const { return unary_.data() + static_cast<std::size_t>(s) * labels_; }

  /// U(x) from scratch, summing explicitly over sites, 2-site and 3-site cliques.
  /// \param labels  n labels
  /// \param threads threads for the clique sums (0 = all cores); integers, or
  ///                weighted sums per fixed chunk of cliques, so the same value
  ///                for any number
  double total(const Labelling& labels, int threads = 1) const;
  /// The part of U that depends on x_s, were x_s = l (others as in labels).
  double local(const Labelling& labels, SiteIndex s, Label l) const;
  /// U(x with x_s = l) − U(x).
  double delta(const Labelling& labels, SiteIndex s, Label l) const {
    return local(labels, s, l) - local(labels, s, labels[s]);
  }
  /// Unary part only: Σ_s α_{x_s} + E_obs(y_s | x_s).
  double unary_total(const Labelling& labels) const;

  /// Throws mrf::Error unless labels has n entries, each < C.
  void check(const Labelling& labels) const;

 private:
  const SiteGraph* graph_;
  int labels_;
  double beta_, beta2_;
  std::vector<double> unary_;  // n by C, row-major
};

/// E_obs(y | l) for one d-vector y and one Gaussian (no α).
double observation_energy(const Eigen::VectorXd& y, const Gaussian& g, ObservationEnergy convention);

}  // namespace mrf
