// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Progress and warnings on stderr. Progress is one line per stage and a
// counter of the optimizer's sweeps or cycles that rewrites itself on a
// terminal; -q silences it. Warnings are always printed, each text once.

#include <functional>
#include <set>
#include <string>

namespace meshmrf_cli {

/// One report of a run to a caller that is not a terminal (the Python
/// module): kind "stage" (a stage or progress line: text), "sweep" (text the
/// stage; sweep, sweeps, temperature, energy) or "warning" (text).
struct ProgressEvent {
  const char* kind;
  const std::string& text;
  int sweep = 0, sweeps = 0;
  double temperature = 0.0, energy = 0.0;
};

class Progress {
 public:
  using Sink = std::function<void(const ProgressEvent&)>;
  /// `prefix` starts every warning (batch mode: "MESH: "), so that a warning
  /// names the mesh it is about.
  explicit Progress(bool quiet, std::string prefix = {});
  /// Prints nothing: every line, stage, sweep and warning (each text once)
  /// goes to `sink`, which may throw to stop the run.
  explicit Progress(Sink sink) : quiet_(true), tty_(false), sink_(std::move(sink)) {}
  /// "meshmrf: <text>" on its own line.
  void line(const std::string& text);
  /// A stage line; the sweep counter is named after the last stage.
  void stage(const std::string& name);
  /// "meshmrf: warning: <text>", also with -q; a text already printed is not
  /// printed again.
  void warning(const std::string& text);
  /// Sweep counter: "<stage> sweep i/n  T = …  U = …" (annealing) or
  /// "expansion cycle i/n  U = …". Off a terminal every 10th sweep is a line,
  /// and every cycle of the expansion (each takes C minimum cuts).
  void sweep(int sweep, int sweeps, double temperature, double energy);

 private:
  void end_counter();
  bool quiet_, tty_, counter_open_ = false;
  std::string prefix_, stage_ = "anneal";
  std::set<std::string> warned_;
  Sink sink_;
};

}  // namespace meshmrf_cli
