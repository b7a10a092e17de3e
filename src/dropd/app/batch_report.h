#pragma once

// The summary of a `dropd batch`: one Markdown row and one JSON entry per named run (median ATE
// and FPS over its repeats), written to OUT/summary.md and OUT/summary.json. Shared by the local
// runner, the Slurm collection and `--collect`, so every path writes the same files.

#include <filesystem>
#include <string>
#include <vector>

#include "dropd/app/batch_runner.h"

namespace dropd::app {

struct BatchReport {
  std::string markdown;     // what summary.md holds (and the command prints)
  bool any_failed = false;  // some job of some run failed
};

// Writes OUT/summary.md and OUT/summary.json for `results` (in plan order); `plan` is the plan
// file as the user named it, shown in both.
BatchReport WriteBatchReport(const std::string& plan, const std::filesystem::path& out,
                             const std::vector<BatchJobResult>& results);

}  // namespace dropd::app
