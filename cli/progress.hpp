// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Progress and warnings on stderr. Progress is one line per stage and a
// counter of the optimizer's sweeps or cycles that rewrites itself on a
// terminal; -q silences it. Warnings are always printed, each text once.

#include <set>
#include <string>

namespace meshmrf_cli {

class Progress {
 public:
  /// `prefix` starts every warning (batch mode: "MESH: "), so that a warning
  /// names the mesh it is about.
  explicit Progress(bool quiet, std::string prefix = {});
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
};

}  // namespace meshmrf_cli
