// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file icm.hpp
/// Iterated conditional modes (Besag 1986): zero-temperature sweeps.

#include <mrf/energy.hpp>
#include <mrf/optimize_result.hpp>

namespace mrf {

struct IcmOptions {
  /// Sweeps at most; stops earlier when a sweep changes no label.
  int max_sweeps = 1000;
  /// Optional progress callback (temperature reported as 0).
  SweepCallback on_sweep;
};

/// Visits sites in index order, giving each the label of lowest local energy
/// U_s(l) (its own label on ties), until a sweep changes nothing. The energy
/// never increases.
/// \param labels n initial labels, each < C
OptimizeResult icm(const Energy& energy, Labelling labels, const IcmOptions& options = {});

}  // namespace mrf
