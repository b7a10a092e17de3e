#pragma once

// A one-line progress bar on stderr for long runs: frames done, total, FPS and the estimated time
// left. It stays silent for the first seconds (short runs print nothing) and, when stderr is not a
// terminal, prints a plain line every 10% instead of redrawing.

#include <cstddef>
#include <optional>
#include <string>

#include "dropd/core/stopwatch.h"

namespace dropd::app {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label, double quiet_seconds = 2.0);
  ~ProgressBar();

  void Update(std::size_t done, std::optional<std::size_t> total);
  void Finish();

 private:
  std::string label_;
  double quiet_seconds_;
  Stopwatch timer_;
  bool tty_;
  bool drawn_ = false;
  int last_decile_ = -1;
  double last_draw_s_ = -1.0;
};

}  // namespace dropd::app
