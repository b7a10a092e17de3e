#include "dropd/app/report_inputs.h"

#include <spdlog/spdlog.h>

#include <fstream>
#include <map>
#include <sstream>

#include "dropd/core/errors.h"
#include "dropd/core/regular_file.h"
#include "dropd/io/sequence_factory.h"
#include "dropd/io/tum_trajectory_io.h"

namespace dropd::app {
namespace {

std::string ReadText(const std::filesystem::path& path) {
  return ReadRegularFile(path, kMaxTextFileBytes);
}

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream s(line);
  std::string field;
  while (std::getline(s, field, ',')) fields.push_back(field);
  return fields;
}

// The sequence named in the run's config, if it can still be opened and has ground truth.
std::optional<std::filesystem::path> DatasetGroundTruth(const nlohmann::json& metrics,
                                                        std::string* why) {
  const auto config = metrics.find("config");
  if (config == metrics.end() || !config->contains("dataset") ||
      !(*config)["dataset"].is_string()) {
    *why = "metrics.json names no dataset";
    return std::nullopt;
  }
  const std::string dataset = (*config)["dataset"].get<std::string>();
  try {
    auto reader = io::OpenSequence(dataset);
    if (auto path = reader->GroundTruthPath()) return path;
    *why = "the dataset '" + dataset + "' has no ground truth";
  } catch (const Error& e) {
    *why = std::string("cannot open the dataset: ") + e.what();
  }
  return std::nullopt;
}

}  // namespace

std::vector<ReportFrameRow> ParseFramesCsv(const std::string& text, const std::string& source) {
  std::stringstream in(text);
  std::string line;
  if (!std::getline(in, line)) return {};
  std::map<std::string, std::size_t> column;
  const auto header = SplitCommas(line);
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  for (const char* required : {"index", "timestamp", "state"}) {
    if (!column.count(required))
      throw InputError(source, std::string("no column '") + required + "'");
  }
  std::vector<ReportFrameRow> rows;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const auto f = SplitCommas(line);
    if (f.size() != header.size()) {
      throw InputError(
          source + ":" + std::to_string(line_number),
          "expected " + std::to_string(header.size()) + " fields, got " + std::to_string(f.size()));
    }
    const auto integer = [&](const char* name) {
      const auto it = column.find(name);
      return it == column.end() ? 0 : std::stoi(f[it->second]);
    };
    try {
      ReportFrameRow row;
      row.index = static_cast<std::size_t>(std::stoul(f[column["index"]]));
      row.timestamp = std::stod(f[column["timestamp"]]);
      row.state = f[column["state"]];
      row.keypoints = integer("keypoints");
      row.removed_dynamic = integer("removed_dynamic");
      row.dropped_geometry = integer("dropped_geometry");
      row.kept_static_instance = integer("kept_static_instance");
      row.matches = integer("matches");
      row.inliers = integer("inliers");
      row.keyframe = integer("keyframe") != 0;
      rows.push_back(std::move(row));
    } catch (const std::logic_error&) {
      throw InputError(source + ":" + std::to_string(line_number), "a field is not a number");
    }
  }
  return rows;
}

ReportInputs LoadReportInputs(const std::filesystem::path& run_dir,
                              const std::optional<std::filesystem::path>& groundtruth,
                              bool look_up_dataset) {
  ReportInputs inputs;
  const auto metrics_path = run_dir / "metrics.json";
  try {
    inputs.metrics = nlohmann::json::parse(ReadText(metrics_path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(metrics_path.string(), std::string("not valid JSON: ") + e.what());
  }
  // Valid JSON is not enough: an empty or foreign object would give a report of blanks.
  for (const char* key : {"frames", "tracked_frames"}) {
    if (!inputs.metrics.is_object() || !inputs.metrics.contains(key) ||
        !inputs.metrics[key].is_number()) {
      throw InputError(metrics_path.string(), std::string("not the metrics.json of a dropd run (no "
                                                          "number '") +
                                                  key + "')");
    }
  }
  const auto trajectory_path = run_dir / "CameraTrajectory.txt";
  if (std::filesystem::exists(trajectory_path))
    inputs.estimate = io::ReadTumTrajectory(trajectory_path);
  const auto frames_path = run_dir / "frames.csv";
  if (std::filesystem::exists(frames_path)) {
    inputs.frames = ParseFramesCsv(ReadText(frames_path), frames_path.string());
  }
  std::optional<std::filesystem::path> gt_path = groundtruth;
  if (!gt_path && look_up_dataset) {
    gt_path = DatasetGroundTruth(inputs.metrics, &inputs.groundtruth_source);
  } else if (!gt_path) {
    inputs.groundtruth_source = "the sequence has no ground truth";
  }
  if (gt_path) {
    inputs.groundtruth = io::ReadTumTrajectory(*gt_path);
    inputs.groundtruth_source = gt_path->string();
  } else {
    spdlog::warn("report: no ground truth ({})", inputs.groundtruth_source);
  }
  return inputs;
}

}  // namespace dropd::app
