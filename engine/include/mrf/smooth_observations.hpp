// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file smooth_observations.hpp
/// Neighbour averaging of per-site observations.

#include <Eigen/Core>

#include <mrf/site_graph.hpp>

namespace mrf {

/// `passes` synchronous passes of y_s ← (y_s + Σ_t y_t) / (1 + deg s) over the
/// neighbours t of s. On a spatially coherent field the averaging divides the
/// noise, not the contrast between regions, which is why k-means on the
/// result follows regions rather than value ranges.
/// \param observations n by d matrix (n = graph.size())
/// \param passes       ≥ 0 (0 returns the observations)
/// \throws mrf::Error on a row count other than n or passes < 0
Eigen::MatrixXd smooth_observations(const SiteGraph& graph, const Eigen::MatrixXd& observations, int passes);

}  // namespace mrf
