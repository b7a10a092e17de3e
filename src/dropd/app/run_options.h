#pragma once

// The command-line flags shared by `dropd run`, `dropd demo`, `dropd bench` and `dropd ablate`,
// and how they override the YAML config: flags win over the file, the file over the defaults.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>

#include "dropd/system/run_config.h"

namespace dropd::app {

struct RunFlags {
  std::string dataset;
  std::string config;
  std::string out = "dropd_output";
  std::optional<std::string> depth;      // sensor | fastdepth | MODEL_PATH | simulated[:PRESET]
  std::optional<std::string> keypoints;  // keynet | orb
  std::optional<std::string> masks;      // yolo | selfie | none | gt
  std::optional<int> features;
  std::optional<std::string> camera;     // preset name
  std::optional<std::string> depth_scale;  // auto | raw | global | map_consistent
  std::optional<std::string> depth_prior;  // doubt | fixed | orbslam3 (slam.depth_prior)
  std::optional<double> global_scale;
  std::optional<double> d_max;
  std::optional<std::string> loop_closing;  // on | off
  std::optional<std::string> save_map;
  std::optional<std::string> load_map;
  bool localization = false;
  std::optional<int> max_frames;
  bool sequential = false;
  bool live = false;                // run.live: drop frames instead of queueing when behind
  std::optional<double> live_rate;  // run.live_rate: replay speed, 0 = as fast as the source
  bool json = false;
  bool report = false;     // also write report.html (report_writer.h)
  bool overwrite = false;  // replace an earlier run's results in `out` (output_folder.h)
};

void AddRunFlags(CLI::App* cmd, RunFlags* flags);

// Defaults <- YAML (flags.config) <- flags.
RunConfig ResolveRunConfig(const RunFlags& flags);

// Human-readable end-of-run summary (stdout).
std::string FormatRunSummary(const nlohmann::json& metrics, const std::filesystem::path& out_dir);

}  // namespace dropd::app
