// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file optimize.hpp
/// One entry point for every optimizer of the MAP labelling.

#include <array>
#include <string_view>

#include <mrf/anneal.hpp>
#include <mrf/enum_names.hpp>
#include <mrf/graph_cut.hpp>
#include <mrf/icm.hpp>
#include <mrf/trws.hpp>

namespace mrf {

enum class Optimizer {
  /// Simulated annealing with Metropolis updates (the paper).
  anneal,
  /// Simulated annealing with heat-bath (Gibbs sampler) updates, same schedule.
  gibbs,
  /// Iterated conditional modes from the initial labels.
  icm,
  /// Global minimum by one minimum cut (C ≤ 2, β ≥ 0).
  exact,
  /// α-expansion by minimum cuts from the initial labels (β ≥ 0).
  expansion,
  /// Sequential tree-reweighted message passing (any C, any β), with a lower bound.
  trws,
  /// The best the model allows (docs/benchmarks.md): exact for C ≤ 2,
  /// expansion for C > 2, or anneal + polish when β < 0 makes cuts inapplicable.
  automatic,
};

/// The names of the optimizers ("auto" for automatic), with a phrase of help each.
inline constexpr std::array<EnumName<Optimizer>, 7> optimizer_names{{
    {Optimizer::automatic, "auto", "exact for C <= 2, expansion for C > 2, anneal + polish if beta < 0"},
    {Optimizer::anneal, "anneal", "the paper's Metropolis annealing"},
    {Optimizer::gibbs, "gibbs", "heat-bath annealing"},
    {Optimizer::icm, "icm", ""},
    {Optimizer::exact, "exact", "global minimum by one minimum cut, C <= 2"},
    {Optimizer::expansion, "expansion", "alpha-expansion by minimum cuts"},
    {Optimizer::trws, "trws", "tree-reweighted message passing, with a lower bound"},
}};

/// The name of `o` in optimizer_names.
constexpr std::string_view to_string(Optimizer o) { return enum_name(optimizer_names, o); }
/// Parses a name of optimizer_names; throws mrf::Error otherwise.
inline Optimizer parse_optimizer(std::string_view name) { return parse_enum(optimizer_names, name, "optimizer"); }

struct OptimizeOptions {
  Optimizer method = Optimizer::anneal;
  /// Schedule, seed and sweep callback of anneal and gibbs (update is set by method).
  AnnealOptions schedule;
  /// Run ICM to convergence after anneal or gibbs (a zero-temperature polish).
  bool polish = false;
  int max_icm_sweeps = 1000;
  int max_expansion_cycles = 20;
  /// Iterations and stopping rule of trws (its on_sweep, if unset, is the schedule's).
  TrwsOptions trws;
};

/// The options with Optimizer::automatic replaced by the concrete method for
/// this energy (and polish switched on for the anneal fallback); other
/// methods are returned unchanged.
OptimizeOptions resolve_optimizer(const Energy& energy, OptimizeOptions options);

/// Runs the chosen optimizer from `labels` (n entries, each < C; exact and
/// trws do not start from them, but they are their start_energy). The result's energy
/// is always recomputed from scratch and is never above that of `labels`:
/// anneal and gibbs return the lowest labelling seen after a sweep (then
/// polished), and a result above the start is replaced by the start
/// (OptimizeResult::start_kept). The trace is that of the run; exact and
/// trws also set OptimizeResult::lower_bound.
/// \throws mrf::Error when the method cannot represent the model
OptimizeResult optimize(const Energy& energy, Labelling labels, const OptimizeOptions& options = {});

}  // namespace mrf
