#pragma once

// Summaries of repeated `dropd run` jobs for the benchmark, ablation and batch tables: medians of
// ATE (as is standard for repeated SLAM runs) and FPS over the successful repeats, failure
// counts, and the Markdown cell and table formatting those commands share.

#include <limits>
#include <string>
#include <vector>

#include "dropd/app/batch_runner.h"

namespace dropd::app {

struct RunStats {
  static constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  int runs = 0;
  int ok = 0;         // runs that finished (done or skipped as done)
  int evaluated = 0;  // of those, runs with an ATE
  // Medians over the successful runs; NaN when there is none (or no run was evaluated).
  double median_ate_se3 = kNan;  // metres
  double median_ate_sim3 = kNan;
  double median_sim3_scale = kNan;
  double median_fps = kNan;
  double median_frames = kNan;
  std::string first_error;  // of the first failed run, "" if none failed
  nlohmann::json ToJson() const;
};

RunStats SummarizeRuns(const std::vector<const BatchJobResult*>& runs);

// A Markdown table cell for an ATE: "0.0123" (4 decimals below 0.1 m, else 3, as the paper
// prints), "X" when every run failed or lost tracking, "-" when not evaluated, with "(k/n)" when
// only some runs succeeded.
std::string AteCell(const RunStats& stats, bool sim3 = false);
std::string NumberCell(double value, int decimals);

// Rows of cells -> a Markdown table with a header row and an alignment row.
std::string MarkdownTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows);

}  // namespace dropd::app
