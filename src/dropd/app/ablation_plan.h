#pragma once

// `dropd ablate`: the paper's ablations (masks on/off, Key.Net vs ORB, depth sources and clipping,
// depth scaling strategies, feature budgets) on any one sequence, as one table with the paper's
// fr3/walking_xyz numbers beside ours. What can run depends on the dataset and the models present
// (DatasetFacts); the plan of settings and table rows is a pure function of those facts, so it is
// tested without running anything. Identical settings (the baseline appears in every group) run
// once and fill several rows.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dropd/app/batch_runner.h"
#include "dropd/app/batch_summary.h"

namespace dropd::app {

struct DatasetFacts {
  bool sensor_depth = false;  // the sequence has depth maps (depth.txt)
  bool rendered_masks =
      false;  // mask.txt: a DropD synthetic sequence, masks "gt" and simulated depth
  bool fastdepth_model = false;  // under DROPD_MODELS
  bool keynet_model = false;
  bool yolo_model = false;
  // Depth source -> global scale factor (sensor / predicted), for the "Global" rows; sources
  // without one get a note instead.
  std::map<std::string, double> global_factors;
};

// Inspects the dataset folder and the models root; global_factors stays empty (calibrating them
// needs runs, see ablate_command.cc).
DatasetFacts InspectDataset(const std::filesystem::path& dataset);

// One `dropd run` configuration.
struct AblationSetting {
  std::string depth = "fastdepth";
  std::string keypoints = "keynet";
  std::string masks = "yolo";
  int features = 1000;
  std::string scale = "raw";  // raw | global | map_consistent | per_frame (depth.scaling oracle)
  std::optional<double> global_factor;
  std::optional<double> d_max;  // metres; nullopt = the source's own range

  std::string Slug() const;  // unique folder name
  std::vector<std::string> RunArgs() const;
  std::map<std::string, std::string> Overrides() const;
  bool operator==(const AblationSetting& other) const { return Slug() == other.Slug(); }
};

struct AblationRow {
  std::string group;
  std::string label;
  std::optional<std::size_t> setting;  // index into AblationPlan::settings; nullopt = skipped
  std::string note;                    // why it was skipped, or a remark
  std::string paper;                   // the paper's number for the closest row, with its source
};

struct AblationPlan {
  AblationSetting baseline;
  std::vector<AblationSetting> settings;  // distinct settings to run
  std::vector<AblationRow> rows;
  std::vector<std::string> notes;  // about the baseline and skipped groups
};

// The groups, in table order: masks, keypoints, depth, scale, features.
const std::vector<std::string>& AblationGroups();
// "" = all groups; else comma-separated names, ConfigError for an unknown one.
std::vector<std::string> ParseAblationGroups(const std::string& csv);

// The clipping thresholds (m) and feature budgets the paper evaluates.
const std::vector<double>& AblationClipThresholds();
const std::vector<int>& AblationFeatureBudgets();

AblationPlan PlanAblation(const DatasetFacts& facts, const std::vector<std::string>& groups);

// runs jobs per setting, folders <out_root>/<slug>/run<K>; extra_args go to every run.
std::vector<BatchJob> AblationJobs(const AblationPlan& plan, const std::string& dataset, int runs,
                                   const std::vector<std::string>& extra_args,
                                   const std::filesystem::path& base_config,
                                   const std::filesystem::path& out_root);

// stats: one per plan.settings entry.
std::string FormatAblationMarkdown(const AblationPlan& plan, const std::vector<RunStats>& stats,
                                   const std::string& dataset, int runs);
nlohmann::json AblationToJson(const AblationPlan& plan, const std::vector<RunStats>& stats,
                              const std::string& dataset);

}  // namespace dropd::app
