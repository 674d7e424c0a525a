// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/energy.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Cholesky>

#include <mrf/error.hpp>

#include <mrf/detail/parallel.hpp>

#include "clique_relations.hpp"


namespace mrf {

std::vector<std::size_t> label_counts(const Labelling& labels, int C) {
  std::vector<std::size_t> counts(static_cast<std::size_t>(C), 0);
  for (Label l : labels) {
    if (l >= C) throw Error("label " + std::to_string(l) + " out of range (C = " + std::to_string(C) + ")");
    ++counts[l];
  }
  return counts;
}

void check_labelling_size(const Labelling& labels, std::size_t sites) {
  if (labels.size() != sites)
    throw Error("labelling has " + std::to_string(labels.size()) + " entries for " + std::to_string(sites) + " sites");
}

namespace {

struct Factored {
  Eigen::LLT<Eigen::MatrixXd> llt;
  double log_normaliser;  // ½ ln det(2πΣ)
};

Factored factor(const Gaussian& g, int label) {
  const auto d = g.mean.size();
  if (d == 0 || g.covariance.rows() != d || g.covariance.cols() != d)
    throw Error("label " + std::to_string(label) + ": covariance is not " + std::to_string(d) + " by " +
                std::to_string(d));
  Factored f{Eigen::LLT<Eigen::MatrixXd>(g.covariance), 0.0};
  if (f.llt.info() != Eigen::Success || !g.covariance.allFinite() || !g.mean.allFinite())
    throw Error("label " + std::to_string(label) + ": covariance is not positive definite");
  const Eigen::VectorXd diag = f.llt.matrixL().toDenseMatrix().diagonal();
  f.log_normaliser = 0.5 * static_cast<double>(d) * std::log(2.0 * std::numbers::pi) + diag.array().log().sum();
  return f;
}

double energy_of(const Factored& f, const Eigen::VectorXd& diff, ObservationEnergy convention) {
  const double maha = f.llt.matrixL().solve(diff).squaredNorm();
  return convention == ObservationEnergy::nll ? 0.5 * maha + f.log_normaliser : maha;
}

}  // namespace

double observation_energy(const Eigen::VectorXd& y, const Gaussian& g, ObservationEnergy convention) {
  return energy_of(factor(g, 0), y - g.mean, convention);
}

Energy::Energy(const SiteGraph& graph, const Model& model, const Eigen::MatrixXd& observations, int threads)
    : graph_(&graph), labels_(model.labels()), beta_(model.beta), beta2_(model.beta2) {
  if (threads < 0) throw Error("threads must be >= 0");
  const std::size_t n = graph.size();
  if (labels_ < 1 || labels_ > max_labels)
    throw Error("number of labels must be in [1, " + std::to_string(max_labels) + "], got " +
                std::to_string(labels_));
  if (!std::isfinite(beta_) || !std::isfinite(beta2_)) throw Error("beta is not finite");
  for (int l = 0; l < labels_; ++l)
    if (!std::isfinite(model.alpha[l])) throw Error("alpha of label " + std::to_string(l) + " is not finite");
  unary_.resize(n * labels_);
  if (model.gaussians.empty()) {
    for (std::size_t s = 0; s < n; ++s)
      for (int l = 0; l < labels_; ++l) unary_[s * labels_ + l] = model.alpha[l];
    return;
  }

  if (static_cast<int>(model.gaussians.size()) != labels_)
    throw Error("model has " + std::to_string(model.gaussians.size()) + " Gaussians for " +
                std::to_string(labels_) + " labels");
  if (static_cast<std::size_t>(observations.rows()) != n)
    throw Error("observations have " + std::to_string(observations.rows()) + " rows for " + std::to_string(n) +
                " sites");
  const auto d = observations.cols();
  std::vector<Factored> factored;
  for (int l = 0; l < labels_; ++l) {
    if (model.gaussians[l].mean.size() != d)
      throw Error("label " + std::to_string(l) + ": mean has dimension " +
                  std::to_string(model.gaussians[l].mean.size()) + ", observations " + std::to_string(d));
    factored.push_back(factor(model.gaussians[l], l));
  }
  const bool nll = model.observation == ObservationEnergy::nll;
  // Each entry depends on its site only: chunks of sites on any number of
  // threads give the same table.
  detail::for_chunks(n, std::size_t{1} << 15, detail::worker_count(threads, n), [&](std::size_t begin, std::size_t end,
                                                                                  std::size_t, std::size_t) {
    for (std::size_t s = begin; s < end; ++s)
      for (int l = 0; l < labels_; ++l) unary_[s * labels_ + l] = model.alpha[l];
    for (int l = 0; l < labels_; ++l) {
      const Factored& f = factored[static_cast<std::size_t>(l)];
      if (d == 1) {  // scalar fast path: the common case, and 1M-site meshes
        const double mu = model.gaussians[l].mean[0];
        const double inv_var = 1.0 / model.gaussians[l].covariance(0, 0);
        const double scale = nll ? 0.5 : 1.0, offset = nll ? f.log_normaliser : 0.0;
        for (std::size_t s = begin; s < end; ++s) {
          const double r = observations(static_cast<Eigen::Index>(s), 0) - mu;
          unary_[s * labels_ + l] += scale * r * r * inv_var + offset;
        }
      } else {
        for (std::size_t s = begin; s < end; ++s) {
          const Eigen::VectorXd diff =
              observations.row(static_cast<Eigen::Index>(s)).transpose() - model.gaussians[l].mean;
          unary_[s * labels_ + l] += energy_of(f, diff, model.observation);
        }
      }
    }
  });
}

void Energy::check(const Labelling& labels) const {
  check_labelling_size(labels, graph_->size());
  for (std::size_t s = 0; s < labels.size(); ++s)
    if (labels[s] >= labels_)
      throw Error("site " + std::to_string(s) + ": label " + std::to_string(labels[s]) + " out of range (C = " +
                  std::to_string(labels_) + ")");
}

double Energy::unary_total(const Labelling& labels) const {
  double sum = 0.0;
  for (std::size_t s = 0; s < labels.size(); ++s) sum += unary_[s * labels_ + labels[s]];
  return sum;
}

double Energy::total(const Labelling& labels, int threads) const {
  check(labels);
  if (threads < 0) throw Error("threads must be >= 0");
  const std::vector<Triple>& triples = graph_->triples();
  const std::vector<Pair>& pairs = graph_->pairs();
  constexpr std::size_t chunk = std::size_t{1} << 16;
  const std::size_t workers = detail::worker_count(threads, triples.size());
  auto agree = [&](const Triple& t) {
    return (labels[t[0]] == labels[t[1]]) + (labels[t[1]] == labels[t[2]]) + (labels[t[0]] == labels[t[2]]);
  };
  // Σ w_c times the equal pairs of each clique, per chunk, then chunk by chunk
  // in order: the same sum on any number of threads. Unweighted, the sums are
  // integers (Sum = long long): accumulated exactly, scaled once. γ counts
  // ordered pairs: each unordered equal pair contributes −2.
  const auto energy = [&](auto zero, auto w3, auto w2) {
    using Sum = decltype(zero);
    std::vector<Sum> part(detail::chunk_count(triples.size(), chunk), zero);
    detail::for_chunks(triples.size(), chunk, workers, [&](std::size_t begin, std::size_t end, std::size_t task,
                                                           std::size_t) {
      Sum equal = zero;
      for (std::size_t i = begin; i < end; ++i) equal += w3(i) * agree(triples[i]);
      part[task] = equal;
    });
    Sum equal3 = zero, equal2 = zero;
    for (Sum p : part) equal3 += p;
    for (std::size_t i = 0; i < pairs.size(); ++i) equal2 += w2(i) * (labels[pairs[i][0]] == labels[pairs[i][1]]);
    return unary_total(labels) - 2.0 * beta_ * static_cast<double>(equal3) -
           2.0 * beta2_ * static_cast<double>(equal2);
  };
  const auto one = [](std::size_t) { return 1LL; };
  if (!graph_->weighted()) return energy(0LL, one, one);
  const std::span<const double> w3 = graph_->triple_weights(), w2 = graph_->pair_weights();
  return energy(0.0, [&](std::size_t i) { return w3[i]; }, [&](std::size_t i) { return w2[i]; });
}

double Energy::local(const Labelling& labels, SiteIndex s, Label l) const {
  const auto neighbours = graph_->neighbours(s);
  return detail::with_relations(*graph_, [&](const auto* relations) {
    using Sum = detail::RelationSum<decltype(*relations)>;
    const auto* cliques = relations + graph_->neighbour_offsets()[s];
    Sum agree3 = 0, agree2 = 0;
    for (std::size_t k = 0; k < neighbours.size(); ++k) {
      if (labels[neighbours[k]] != l) continue;
      agree3 += cliques[k].triples;
      agree2 += cliques[k].pairs;
    }
    return unary(s, l) - 2.0 * beta_ * static_cast<double>(agree3) - 2.0 * beta2_ * static_cast<double>(agree2);
  });
}

}  // namespace mrf
