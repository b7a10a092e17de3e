#include "dropd/app/speed_benchmark.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "dropd/app/batch_summary.h"
#include "dropd/app/paper_results.h"
#include "dropd/core/errors.h"
#include "dropd/core/regular_file.h"

#include <yaml-cpp/yaml.h>

namespace dropd::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kDefaultLabel = "default";

// One row of the table: a number in metrics.json (JSON pointer) and how to print it.
struct SpeedRow {
  const char* key;      // results.json name
  const char* title;    // results.md row
  const char* pointer;  // into metrics.json
  int decimals;
};

// Per-module times are means over frames (metrics.json "timing"): with segmentation on every Nth
// frame only a median would hide its cost. The keypoint detector's ORB descriptors are their own
// row, as the front end times them.
const std::vector<SpeedRow>& Rows() {
  static const std::vector<SpeedRow> rows = {
      {"frames", "frames processed", "/frames", 0},
      {"fps", "**FPS** (wall, whole run, back end included)", "/fps", 1},
      {"cpu_ms_per_frame", "CPU ms / frame (all threads)", "/resources/cpu_ms_per_frame", 1},
      {"frontend_ms", "front end ms", "/timing/frontend_total/mean_ms", 1},
      {"depth_ms", "- depth ms", "/timing/depth/mean_ms", 1},
      {"keypoints_ms", "- keypoints ms", "/timing/keypoints/mean_ms", 1},
      {"descriptors_ms", "- descriptors ms", "/timing/descriptors/mean_ms", 1},
      {"segmentation_ms", "- segmentation ms", "/timing/segmentation/mean_ms", 1},
      {"fusion_ms", "- fusion ms", "/timing/fusion/mean_ms", 1},
      {"tracking_ms", "tracking ms", "/timing/tracking/mean_ms", 1},
      {"local_mapping_ms", "local mapping ms / keyframe",
       "/timing/local_mapping_per_keyframe/mean_ms", 1},
      {"keyframes", "keyframes", "/keyframes", 0},
      {"map_points", "map points", "/map_points", 0},
      {"peak_rss_mib", "peak RSS MiB", "/resources/peak_rss_mib", 0},
      {"ate_se3_m", "ATE se3 m", "/ate_se3/rmse", 4},
      {"ate_sim3_m", "ATE sim3 m", "/ate_sim3/rmse", 4},
  };
  return rows;
}

// Config files are small; anything larger is not one.
constexpr std::size_t kMaxConfigBytes = 1 << 20;

YAML::Node LoadMap(const fs::path& file) {
  if (file.empty()) return YAML::Node(YAML::NodeType::Map);
  YAML::Node node;
  try {
    node = YAML::Load(ReadRegularFile(file, kMaxConfigBytes));
  } catch (const YAML::Exception& e) {
    throw InputError(file.string(), std::string("cannot read config: ") + e.what());
  }
  if (node.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!node.IsMap()) throw InputError(file.string(), "a config file must be a YAML map");
  return node;
}

void MergeInto(YAML::Node target, const YAML::Node& overlay) {
  for (const auto& entry : overlay) {
    const std::string key = entry.first.as<std::string>();
    YAML::Node child = target[key];
    if (entry.second.IsMap() && child.IsMap()) {
      MergeInto(child, entry.second);
    } else {
      target[key] = YAML::Clone(entry.second);
    }
  }
}

// The paper's speed, for scale (its GPU machine; ours is the CPU this runs on).
std::string PaperFpsLine() {
  return std::string("Paper (full system, tab:runtime_profile): ") + PaperFullSystemFps() +
         " FPS on fr3/walking_xyz, " + kPaperHardware + ".";
}

double Lookup(const nlohmann::json& metrics, const char* pointer) {
  if (!metrics.is_object()) return std::numeric_limits<double>::quiet_NaN();
  const nlohmann::json::json_pointer p(pointer);
  if (!metrics.contains(p) || !metrics[p].is_number()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return metrics[p].get<double>();
}

}  // namespace

std::string MergeYamlConfigs(const fs::path& base, const fs::path& overlay) {
  YAML::Node root = LoadMap(base);
  MergeInto(root, LoadMap(overlay));
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

std::vector<SpeedConfig> ParseSpeedConfigs(const std::string& list) {
  std::vector<SpeedConfig> configs;
  std::set<std::string> labels;
  std::stringstream s(list);
  std::string part;
  while (std::getline(s, part, ',')) {
    if (part.empty()) continue;
    SpeedConfig c;
    if (part == kDefaultLabel) {
      c.label = kDefaultLabel;
    } else {
      c.file = fs::absolute(part);
      if (!fs::is_regular_file(c.file)) {
        throw ConfigError("--configs", "'" + part + "' is not a config file (or 'default')");
      }
      c.label = c.file.stem().string();
    }
    if (!labels.insert(c.label).second) {
      throw ConfigError("--configs", "two configurations are called '" + c.label + "'");
    }
    configs.push_back(c);
  }
  if (configs.empty()) throw ConfigError("--configs", "names no configuration");
  return configs;
}

void SpeedOptions::Check() const {
  if (dataset.empty()) throw ConfigError("--dataset", "is required");
  if (!base_config.empty() && !fs::is_regular_file(base_config)) {
    throw ConfigError("--base", "'" + base_config.string() + "' is not a config file");
  }
  if (configs.empty()) throw ConfigError("--configs", "names no configuration");
  if (runs < 1) throw ConfigError("--runs", "must be >= 1, got " + std::to_string(runs));
  if (max_frames && *max_frames < 1) {
    throw ConfigError("--max-frames", "must be >= 1, got " + std::to_string(*max_frames));
  }
}

std::vector<BatchJob> PlanSpeedBenchmark(const SpeedOptions& options, const fs::path& out_root) {
  options.Check();
  std::vector<BatchJob> jobs;
  for (int run = 1; run <= options.runs; ++run) {
    for (const SpeedConfig& config : options.configs) {
      BatchJob job;
      job.name = config.label + "/run" + std::to_string(run);
      job.run_args = {"--dataset", options.dataset.string()};
      if (options.max_frames) {
        job.run_args.insert(job.run_args.end(),
                            {"--max-frames", std::to_string(*options.max_frames)});
      }
      job.run_args.insert(job.run_args.end(), options.extra_args.begin(), options.extra_args.end());
      if (config.file.empty()) {
        job.base_config = options.base_config;
      } else {
        job.base_config =
            options.base_config.empty() ? config.file : out_root / config.label / "config.yaml";
      }
      job.out_dir = out_root / config.label / ("run" + std::to_string(run));
      jobs.push_back(std::move(job));
    }
  }
  return jobs;
}

std::vector<SpeedColumn> CollectSpeedColumns(const SpeedOptions& options,
                                             const std::vector<BatchJobResult>& results) {
  const std::size_t n = options.configs.size();
  std::vector<SpeedColumn> columns(n);
  std::vector<std::vector<const BatchJobResult*>> ok(n);
  for (std::size_t c = 0; c < n; ++c) columns[c].label = options.configs[c].label;
  for (std::size_t i = 0; i < results.size(); ++i) {
    SpeedColumn& column = columns[i % n];
    ++column.runs;
    if (results[i].status == BatchJobResult::Status::kFailed) {
      if (column.first_error.empty()) column.first_error = results[i].error;
    } else {
      ok[i % n].push_back(&results[i]);
    }
  }
  for (std::size_t c = 0; c < n; ++c) {
    columns[c].ok = static_cast<int>(ok[c].size());
    if (ok[c].empty()) continue;
    std::sort(ok[c].begin(), ok[c].end(), [](const auto* a, const auto* b) {
      return a->metrics.value("fps", 0.0) < b->metrics.value("fps", 0.0);
    });
    columns[c].metrics = ok[c][ok[c].size() / 2]->metrics;  // the median run (upper for even n)
  }
  return columns;
}

std::string FormatSpeedMarkdown(const SpeedOptions& options,
                                const std::vector<SpeedColumn>& columns) {
  std::vector<std::string> header = {"quantity"};
  for (const SpeedColumn& c : columns) header.push_back(c.label);
  std::vector<std::vector<std::string>> rows;
  for (const SpeedRow& row : Rows()) {
    std::vector<std::string> cells = {row.title};
    for (const SpeedColumn& c : columns)
      cells.push_back(NumberCell(Lookup(c.metrics, row.pointer), row.decimals));
    rows.push_back(std::move(cells));
  }
  std::string md = "## Speed: " + options.dataset.filename().string() + "\n\n";
  md += MarkdownTable(header, rows);
  md +=
      "\nThreaded `dropd run`, every frame processed; times exclude model loading. Median-FPS run "
      "of " +
      std::to_string(options.runs) + " per configuration.\n\n" + PaperFpsLine() + "\n";
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const SpeedConfig& config = options.configs[c];
    md += "\n- " + config.label + ": " +
          (config.file.empty() ? "built-in defaults" : config.file.string());
    if (!options.base_config.empty()) md += " over " + options.base_config.string();
    md +=
        " (" + std::to_string(columns[c].ok) + "/" + std::to_string(columns[c].runs) + " runs ok)";
    if (!columns[c].first_error.empty()) md += "; first failure: " + columns[c].first_error;
  }
  md += "\n";
  return md;
}

nlohmann::json SpeedResultsToJson(const SpeedOptions& options,
                                  const std::vector<SpeedColumn>& columns) {
  nlohmann::json out = {{"dataset", options.dataset.string()},
                        {"base_config", options.base_config.string()},
                        {"runs", options.runs},
                        {"paper_fps", PaperFpsLine()}};
  out["configurations"] = nlohmann::json::array();
  for (std::size_t c = 0; c < columns.size(); ++c) {
    nlohmann::json values = nlohmann::json::object();
    for (const SpeedRow& row : Rows()) {
      const double v = Lookup(columns[c].metrics, row.pointer);
      values[row.key] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
    }
    out["configurations"].push_back({{"label", columns[c].label},
                                     {"config_file", options.configs[c].file.string()},
                                     {"runs", columns[c].runs},
                                     {"ok", columns[c].ok},
                                     {"first_error", columns[c].first_error},
                                     {"values", values}});
  }
  return out;
}

}  // namespace dropd::app
