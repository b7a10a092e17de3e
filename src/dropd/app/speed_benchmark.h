#pragma once

// `dropd bench speed`: the threaded `dropd run` pipeline on one sequence under two or more
// configurations (today's defaults and, e.g., configs/realtime.yaml), each a child process as in
// the other benchmarks (so peak RSS is that run's own), laid out side by side: wall FPS over the
// whole run (every frame processed, back end included), per-module median ms, CPU ms per frame,
// peak RSS and, with ground truth, ATE. Planning and formatting are pure functions of their inputs
// (tested without running anything); speed_command.cc runs the plan through BatchRunner.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dropd/app/batch_runner.h"

namespace dropd::app {

struct SpeedConfig {
  std::string label;           // "default" or the YAML file's stem ("realtime")
  std::filesystem::path file;  // empty: the built-in defaults (today's configuration)
};

// "default,configs/realtime.yaml" -> one SpeedConfig each; ConfigError naming --configs for an
// empty list, a missing file or two configurations with the same label.
std::vector<SpeedConfig> ParseSpeedConfigs(const std::string& list);

// The YAML text of `base` with every key of `overlay` put over it (maps merged key by key, anything
// else replaced): a configuration's keys on top of the sequence's base config (its camera etc.).
// InputError naming the file for unreadable YAML.
std::string MergeYamlConfigs(const std::filesystem::path& base,
                             const std::filesystem::path& overlay);

struct SpeedOptions {
  std::filesystem::path dataset;        // a TUM folder (real or `dropd sim`), video or images
  std::filesystem::path base_config;    // --base: under every configuration (empty: none)
  std::vector<SpeedConfig> configs;     // at least one; the first is the baseline column
  int runs = 1;                         // repeats per configuration; the median-FPS run is shown
  std::optional<int> max_frames;        // frames per run (none: the whole sequence)
  std::vector<std::string> extra_args;  // given to every run (--depth/--keypoints/--masks ...)
  void Check() const;                   // ConfigError naming the flag
};

// Runs interleaved (run 1 of every configuration, then run 2 ...) so that a change in the
// machine's load spreads over all columns; folders <out_root>/<label>/run<K>. A configuration's
// effective YAML is <out_root>/<label>/config.yaml (written by the caller: MergeYamlConfigs) when
// it has a file and there is a base, its own file without a base, the base for "default".
std::vector<BatchJob> PlanSpeedBenchmark(const SpeedOptions& options,
                                         const std::filesystem::path& out_root);

struct SpeedColumn {
  std::string label;
  int runs = 0;
  int ok = 0;
  nlohmann::json metrics;   // metrics.json of the successful run with the median FPS (null: none)
  std::string first_error;  // of the first failed run
};

// One column per configuration, in options.configs order; `results` in PlanSpeedBenchmark order.
std::vector<SpeedColumn> CollectSpeedColumns(const SpeedOptions& options,
                                             const std::vector<BatchJobResult>& results);

// results.md: the side-by-side table (one row per quantity, one column per configuration), the
// paper's FPS line and notes on failures.
std::string FormatSpeedMarkdown(const SpeedOptions& options,
                                const std::vector<SpeedColumn>& columns);
// results.json: per configuration the same quantities as numbers (null where absent).
nlohmann::json SpeedResultsToJson(const SpeedOptions& options,
                                  const std::vector<SpeedColumn>& columns);

}  // namespace dropd::app
