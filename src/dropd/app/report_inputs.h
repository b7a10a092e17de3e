#pragma once

// What the HTML run report is built from, read back from a finished run's output folder
// (metrics.json, CameraTrajectory.txt, frames.csv) plus the sequence's ground truth, so that
// `dropd report --run DIR` rebuilds the same report `dropd run --report` wrote, minus the frame
// pictures, which only exist while the run is going.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dropd/app/report_frames.h"
#include "dropd/io/trajectory.h"

namespace dropd::app {

// One row of frames.csv.
struct ReportFrameRow {
  std::size_t index = 0;
  double timestamp = 0.0;
  std::string state;
  int keypoints = 0;
  int removed_dynamic = 0;   // dropped by class (mask)
  int dropped_geometry = 0;  // dropped by the motion consistency check (0 in older files)
  int kept_static_instance = 0;  // class-masked but kept: instance measured static (0 in older)
  int matches = 0;
  int inliers = 0;
  bool keyframe = false;
};

struct ReportInputs {
  nlohmann::json metrics;              // metrics.json
  std::vector<ReportFrameRow> frames;  // frames.csv; empty if absent
  io::Trajectory estimate;             // CameraTrajectory.txt
  io::Trajectory groundtruth;          // empty: no ground truth found
  std::string groundtruth_source;      // where it came from, or why there is none
  std::vector<ReportImage> images;     // optional frame pictures
};

// Reads the run folder. InputError if metrics.json is missing or malformed. The ground truth is
// `groundtruth` if given, else (with `look_up_dataset`) the one of the dataset named in
// metrics.json's config, if that sequence still exists and has one.
ReportInputs LoadReportInputs(
    const std::filesystem::path& run_dir,
    const std::optional<std::filesystem::path>& groundtruth = std::nullopt,
    bool look_up_dataset = true);

// frames.csv text -> rows; InputError naming the line for a malformed row.
std::vector<ReportFrameRow> ParseFramesCsv(const std::string& text, const std::string& source);

}  // namespace dropd::app
