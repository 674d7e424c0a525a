// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file optimize_result.hpp
/// What every optimizer returns, and the progress callback it calls.

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include <mrf/labelling.hpp>

namespace mrf {

/// What a progress callback sees, once per sweep (never per site).
struct SweepInfo {
  /// 1-based sweep number i.
  int sweep = 0;
  int sweeps = 0;
  /// T(i) of this sweep.
  double temperature = 0.0;
  /// U(x) after the sweep, at T = 1.
  double energy = 0.0;
  /// Label changes made in this sweep.
  std::size_t changes = 0;
  /// The labels after the sweep (n entries); valid during the call only.
  const Labelling* labels = nullptr;
};
/// Called after every sweep; return false to stop the run early.
using SweepCallback = std::function<bool(const SweepInfo&)>;

/// What every optimizer returns.
struct OptimizeResult {
  /// n labels.
  Labelling labels;
  /// U(labels), recomputed from scratch at the end.
  double energy = 0.0;
  /// U after each sweep (kept incrementally during the run).
  std::vector<double> trace;
  /// Sweeps done (fewer than requested if the callback stopped the run).
  int sweeps = 0;
  bool stopped = false;
  /// optimize: U of the start (recomputed; exact does not use the start), and
  /// whether every labelling the run reached was above it, so that the start is returned.
  double start_energy = 0.0;
  bool start_kept = false;
  /// A lower bound on the minimum of U, from the optimizers that give one
  /// (exact: the minimum itself; trws: its bound); unset for the others.
  std::optional<double> lower_bound;
};

}  // namespace mrf
