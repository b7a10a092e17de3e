#pragma once

// The plan file of `dropd batch` (docs/benchmarking.md): a YAML list of runs, each a dataset,
// `dropd run` flags, config overrides and a repeat count, expanded into one BatchJob per repeat
// under an output root. Relative paths in the plan are relative to the plan file's folder.

#include <filesystem>
#include <string>
#include <vector>

#include "dropd/app/batch_runner.h"

namespace dropd::app {

// Throws ConfigError (naming the key and file:line) / InputError for a malformed plan.
std::vector<BatchJob> ReadBatchPlan(const std::filesystem::path& plan_file,
                                    const std::filesystem::path& out_root);

// The job name without its "/runK" repeat suffix: the key that repeats are grouped by.
std::string JobGroup(const std::string& job_name);

// Job folder "<out_root>/<name>" (one repeat) or "<out_root>/<name>/run<K>" (K from 1).
std::vector<BatchJob> ExpandRepeats(const BatchJob& job, int repeat,
                                    const std::filesystem::path& out_root);

}  // namespace dropd::app
