// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file graph_cut.hpp
/// Minimum-cut optimizers: the exact two-label minimum and α-expansion.
///
/// The prior of eqs. (6)-(8) is a pairwise Potts model: a site pair (s, t)
/// contributes −w_st δ(x_s, x_t) with w_st = 2 (β T_st + β₂ P_st) (see Energy),
/// i.e. w_st [x_s ≠ x_t] up to a constant. With w_st ≥ 0 (β, β₂ ≥ 0) every term
/// is submodular, so for C = 2 one s–t minimum cut gives the global minimum
/// (Greig, Porteous & Seheult 1989), and for C > 2 each α-expansion move is a
/// minimum cut (Boykov, Veksler & Zabih 2001), reaching a local minimum within
/// a factor 2 of the optimum in the Potts prior part. Cuts are computed by
/// the Boykov–Kolmogorov max-flow in a breadth-first order of the sites; of several
/// minimum cuts the one that moves the most sites to α is taken, so the result
/// does not depend on how the sites are numbered (up to rounding between moves
/// of equal energy). See docs/algorithm.md.

#include <mrf/energy.hpp>
#include <mrf/optimize_result.hpp>

namespace mrf {

/// Throws mrf::Error unless the cut-based optimizers can represent the model:
/// β ≥ 0 and β₂ ≥ 0.
void check_cut_representable(const Energy& energy);

/// The global minimum of U for C = 2 (C = 1 is trivial); `threads` fill the
/// network (0 = all cores), with the same result for any number.
/// \throws mrf::Error if C > 2 or β < 0 or β₂ < 0
OptimizeResult minimize_exact(const Energy& energy, int threads = 1);

struct ExpansionOptions {
  /// Cycles over all labels at most; stops after a cycle without improvement.
  int max_cycles = 20;
  /// Called after every cycle (sweep = cycle).
  SweepCallback on_sweep;
  /// Threads filling each label's network the first time (0 = all cores);
  /// the result is the same for any number.
  int threads = 1;
};

/// α-expansion from `labels` (n entries, each < C); never increases U.
/// \throws mrf::Error if β < 0 or β₂ < 0
OptimizeResult alpha_expansion(const Energy& energy, Labelling labels, const ExpansionOptions& options = {});

}  // namespace mrf
