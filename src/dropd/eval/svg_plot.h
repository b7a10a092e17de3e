#pragma once

// A self-contained SVG report figure for one evaluation, viewable in any browser and small enough
// to attach to a CI log: left, the top view of the ground-truth and the aligned estimated
// trajectory on the two axes with the largest extent (equal scale, metres); right, the error of
// each pose over time. No fonts, scripts or images are referenced.

#include <filesystem>
#include <string>
#include <vector>

#include "dropd/core/types.h"
#include "dropd/io/trajectory.h"

namespace dropd::eval {

struct TimedValue {
  Timestamp timestamp = 0.0;
  double value = 0.0;
};

struct SvgPlotOptions {
  int panel_width = 480;                // px, each of the two panels
  int panel_height = 420;               // px
  int margin = 64;                      // px around each panel's plot area, for tick labels
  int target_ticks = 5;                 // approximate number of ticks per axis
  std::string title;                    // first line of the figure, may be empty
  std::string error_label = "ATE [m]";  // y label of the right panel
  void Check() const;                   // ConfigError "plot.<field>"
};

// Escapes & < > " for XML text and attribute values (SVG, HTML).
std::string XmlEscape(const std::string& text);

// Writes atomically. InputError if both trajectories are empty or the file cannot be written.
// Non-finite error values are skipped.
void WriteTrajectorySvg(const std::filesystem::path& path, const io::Trajectory& gt_aligned,
                        const io::Trajectory& est_aligned,
                        const std::vector<TimedValue>& errors_over_time,
                        const SvgPlotOptions& options = {});

// The two axes (0 = x, 1 = y, 2 = z) with the largest extent over both trajectories, in
// increasing order; ties keep the lower axis.
std::pair<int, int> TopViewAxes(const io::Trajectory& a, const io::Trajectory& b);

}  // namespace dropd::eval
