// SPDX-License-Identifier: GPL-3.0-or-later
#include "progress.hpp"

#include <cstdio>
#include <utility>

#include <unistd.h>

namespace meshmrf_cli {

Progress::Progress(bool quiet, std::string prefix)
    : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0), prefix_(std::move(prefix)) {}

void Progress::end_counter() {
  if (counter_open_) std::fputc('\n', stderr);
  counter_open_ = false;
}

void Progress::line(const std::string& text) {
  if (sink_) return sink_({"stage", text});
  if (quiet_) return;
  end_counter();
  std::fprintf(stderr, "meshmrf: %s\n", text.c_str());
}

void Progress::stage(const std::string& name) {
  stage_ = name;
  line(name);
}

void Progress::warning(const std::string& text) {
  if (!warned_.insert(text).second) return;
  if (sink_) return sink_({"warning", text});
  end_counter();
  std::fprintf(stderr, "meshmrf: warning: %s%s\n", prefix_.c_str(), text.c_str());
}

void Progress::sweep(int sweep, int sweeps, double temperature, double energy) {
  if (sink_) return sink_({"sweep", stage_, sweep, sweeps, temperature, energy});
  if (quiet_) return;
  const bool cycles = stage_ == "expansion";
  char text[160];
  if (cycles || stage_ == "icm")  // no temperature
    std::snprintf(text, sizeof text, "%s %s %d/%d  U = %.6g", stage_.c_str(), cycles ? "cycle" : "sweep", sweep,
                  sweeps, energy);
  else if (stage_ == "trws" || stage_ == "certify")  // TRW-S iterations; U of the iteration's labels
    std::snprintf(text, sizeof text, "%s iteration %d/%d  U = %.6g", stage_.c_str(), sweep, sweeps, energy);
  else
    std::snprintf(text, sizeof text, "%s sweep %d/%d  T = %.4f  U = %.6g", stage_.c_str(), sweep, sweeps, temperature,
                  energy);
  if (tty_) {
    std::fprintf(stderr, "\rmeshmrf: %s   ", text);
    counter_open_ = true;
    if (sweep == sweeps) end_counter();
  } else if (cycles || sweep % 10 == 0 || sweep == sweeps) {
    std::fprintf(stderr, "meshmrf: %s\n", text);
  }
  std::fflush(stderr);
}

}  // namespace meshmrf_cli
