#pragma once

// One complete run into an output folder: assemble the pipeline, drive it over the sequence with
// a progress bar and periodic trajectory flushes, write every output (run_outputs.h) and, when
// asked, the HTML report with a few frame pictures. Shared by `dropd run` and `dropd demo`, so the
// demo runs exactly what users run.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "dropd/app/report_frames.h"
#include "dropd/system/run_config.h"

namespace dropd::viewer {
class LiveViewer;
}  // namespace dropd::viewer

namespace dropd::app {

struct RunJobOptions {
  std::filesystem::path out_dir = "dropd_output";
  bool report = false;  // also write out_dir/report.html
  ReportFrameSampler::Options report_frames;
  std::optional<std::string> save_map;  // write the final map here
  std::string progress_label = "dropd run";
  bool handle_interrupt = true;  // SIGINT finishes the current frame and writes results
  viewer::LiveViewer* viewer = nullptr;  // gets every tracked frame and the final map, if set
};

struct RunJobResult {
  nlohmann::json metrics;  // what metrics.json holds
  bool interrupted = false;
  std::optional<std::filesystem::path> report;  // report.html, if written
};

// Throws what Pipeline and the writers throw (ConfigError / InputError / ModelError).
RunJobResult RunToFolder(const RunConfig& config, const RunJobOptions& options);

}  // namespace dropd::app
