#include "dropd/app/ablation_plan.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "dropd/app/paper_results.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/sim/depth_error_model.h"

namespace dropd::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSimulatedPrefix = "simulated:";
constexpr const char* kSensor = "sensor";
constexpr int kFpsDecimals = 1;
constexpr int kScaleDecimals = 3;

std::string Num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", value);
  return buffer;
}

bool IsSimulated(const std::string& depth) { return depth.rfind(kSimulatedPrefix, 0) == 0; }

// The paper's depth-ablation row for a source, and the tag printed beside its numbers. Sources the
// paper did not evaluate are compared with DepthAnythingV2, its default model.
std::pair<std::string, std::string> PaperDepthRow(const std::string& depth) {
  if (depth == kSensor) return {"Depth sensor", "sensor"};
  if (depth == "simulated:unidepth") return {"UniDepthV2", "UniDepthV2"};
  if (depth == "simulated:metric3d") return {"Metric3DV2", "Metric3DV2"};
  return {"DepthAnythingV2", "DAv2"};
}

std::string PaperDepthCell(const std::string& depth, const std::string& column) {
  const auto [row, tag] = PaperDepthRow(depth);
  const std::string cell = PaperDepthAblation().Cell(row, column);
  return cell.empty() || cell == "--" ? "-" : cell + " (" + tag + ", " + column + ")";
}

std::string RuntimeCell(const std::string& row) {
  return PaperRuntimeAblation().Cell(row, "ATE (m)") + " (" + row + ")";
}

std::string ClipColumn(double d_max) { return Num(d_max) + " m"; }

class Planner {
 public:
  explicit Planner(const DatasetFacts& facts) : facts_(facts) {}

  void Baseline() {
    AblationSetting& b = plan_.baseline;
    if (facts_.rendered_masks) {
      b.depth = "simulated:dav2";
    } else if (facts_.fastdepth_model) {
      b.depth = "fastdepth";
    } else if (facts_.sensor_depth) {
      b.depth = kSensor;
      plan_.notes.push_back(
          "no FastDepth model under DROPD_MODELS: the baseline uses sensor depth");
    } else {
      plan_.notes.push_back("no depth model and no sensor depth: runs will fail");
    }
    if (!facts_.keynet_model) {
      b.keypoints = "orb";
      plan_.notes.push_back(
          "no Key.Net weights under DROPD_MODELS: the baseline uses ORB keypoints");
    }
    b.masks = facts_.rendered_masks ? "gt" : facts_.yolo_model ? "yolo" : "none";
    if (b.masks == "none")
      plan_.notes.push_back("no YOLO model and no rendered masks: the baseline runs without masks");
  }

  void Masks() {
    if (plan_.baseline.masks == "none") {
      Skip("masks", "masks on / off", "no segmentation model (yolo) and no rendered masks (gt)");
      return;
    }
    Row("masks", "masks=" + plan_.baseline.masks + " (full system)", plan_.baseline,
        RuntimeCell("Full system"));
    AblationSetting off = plan_.baseline;
    off.masks = "none";
    Row("masks", "masks=none", off, RuntimeCell("w/o YOLOv11 masks"));
  }

  void Keypoints() {
    AblationSetting s = plan_.baseline;
    s.keypoints = "keynet";
    if (facts_.keynet_model) {
      Row("keypoints", "Key.Net", s, RuntimeCell("Full system"));
    } else {
      Skip("keypoints", "Key.Net", "no Key.Net weights under DROPD_MODELS");
    }
    s.keypoints = "orb";
    Row("keypoints", "ORB", s, RuntimeCell("ORB keypoints instead of Key.Net"));
  }

  void Depth() {
    const std::vector<std::string> sources = Sources();
    if (sources.empty())
      Skip("depth", "depth sources", "no sensor depth, no FastDepth model, not synthetic");
    for (const std::string& src : sources) {
      AblationSetting s = plan_.baseline;
      s.depth = src;
      Row("depth", src + ", original range", s, PaperDepthCell(src, "Original"));
      if (src == kSensor) continue;
      if (IsSimulated(src)) {
        Skip("depth", src + ", d_max 3-15 m",
             "simulated depth ignores depth.d_max (its preset's range applies)");
        continue;
      }
      for (double d : AblationClipThresholds()) {
        s.d_max = d;
        Row("depth", src + ", d_max " + ClipColumn(d), s, PaperDepthCell(src, ClipColumn(d)));
      }
    }
  }

  void Scale() {
    bool any = false;
    for (const std::string& src : Sources()) {
      if (src == kSensor) continue;
      any = true;
      AblationSetting s = plan_.baseline;
      s.depth = src;
      Row("scale", src + ", raw", s, PaperDepthCell(src, "Original"));
      const auto factor = facts_.global_factors.find(src);
      AblationSetting g = s;
      if (factor != facts_.global_factors.end()) {
        g.scale = "global";
        g.global_factor = factor->second;
        Row("scale", src + ", global x" + Num(factor->second), g, PaperDepthCell(src, "Global"));
      } else {
        Skip("scale", src + ", global", "no calibrated global scale (needs sensor depth)",
             PaperDepthCell(src, "Global"));
      }
      g.scale = "map_consistent";
      Row("scale",
          src + ", map-consistent" +
              (g.global_factor ? " (first keyframe x" + Num(*g.global_factor) + ")" : ""),
          g, "- (not in the paper)");
      if (facts_.sensor_depth) {
        AblationSetting o = s;
        o.scale = "per_frame";
        Row("scale", src + ", per-frame oracle", o, PaperDepthCell(src, "Per-frame"));
      } else {
        Skip("scale", src + ", per-frame oracle", "needs sensor depth",
             PaperDepthCell(src, "Per-frame"));
      }
    }
    if (!any) Skip("scale", "scaling strategies", "no predicted depth source (only sensor depth)");
  }

  void Features() {
    for (int budget : AblationFeatureBudgets()) {
      AblationSetting s = plan_.baseline;
      s.features = budget;
      const std::string paper =
          PaperFeatureBudget().Cell("Average", "DepthAnythingV2 " + std::to_string(budget));
      Row("features", std::to_string(budget) + " features", s,
          paper + " (DAv2, mean of 8 fr1 per-sequence medians)");
    }
  }

  AblationPlan Take() { return std::move(plan_); }

 private:
  std::vector<std::string> Sources() const {
    std::vector<std::string> sources;
    if (facts_.sensor_depth) sources.push_back(kSensor);
    if (facts_.fastdepth_model) sources.push_back("fastdepth");
    if (facts_.rendered_masks && facts_.sensor_depth) {  // simulated depth perturbs the exact depth
      for (const std::string& preset : sim::DepthErrorModel::PresetNames()) {
        if (preset != kSensor) sources.push_back(kSimulatedPrefix + preset);
      }
    }
    return sources;
  }

  std::size_t Add(const AblationSetting& s) {
    for (std::size_t i = 0; i < plan_.settings.size(); ++i) {
      if (plan_.settings[i] == s) return i;
    }
    plan_.settings.push_back(s);
    return plan_.settings.size() - 1;
  }

  void Row(const std::string& group, const std::string& label, const AblationSetting& s,
           const std::string& paper) {
    const std::size_t index = Add(s);
    plan_.rows.push_back({group, label, index, s == plan_.baseline ? "baseline" : "", paper});
  }

  void Skip(const std::string& group, const std::string& label, const std::string& why,
            const std::string& paper = "-") {
    plan_.rows.push_back({group, label, std::nullopt, "skipped: " + why, paper});
  }

  const DatasetFacts& facts_;
  AblationPlan plan_;
};

}  // namespace

DatasetFacts InspectDataset(const fs::path& dataset) {
  DatasetFacts facts;
  std::error_code ec;
  facts.sensor_depth = fs::is_regular_file(dataset / "depth.txt", ec);
  facts.rendered_masks = fs::is_regular_file(dataset / "mask.txt", ec);
  facts.fastdepth_model = FindModel(kFastDepthModel).has_value();
  facts.keynet_model = FindModel(kKeyNetModel).has_value();
  facts.yolo_model = FindModel(kYoloSegModel).has_value();
  return facts;
}

std::string AblationSetting::Slug() const {
  std::string slug =
      depth + "_" + keypoints + "_" + masks + "_f" + std::to_string(features) + "_" + scale;
  if (global_factor) slug += "_x" + Num(*global_factor);
  if (d_max) slug += "_dmax" + Num(*d_max);
  for (char& c : slug) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') c = '-';
  }
  return slug;
}

std::vector<std::string> AblationSetting::RunArgs() const {
  std::vector<std::string> args = {"--depth", depth, "--keypoints", keypoints,
                                   "--masks", masks, "--features",  std::to_string(features)};
  if (scale == "global" || scale == "map_consistent") {
    args.insert(args.end(), {"--depth-scale", scale});
    if (global_factor) args.insert(args.end(), {"--global-scale", Num(*global_factor)});
  } else {
    // The paper's "raw" and per-frame rows use the depth as given, not DropD's default (auto).
    args.insert(args.end(), {"--depth-scale", "raw"});
  }
  if (d_max) args.insert(args.end(), {"--d-max", Num(*d_max)});
  return args;
}

std::map<std::string, std::string> AblationSetting::Overrides() const {
  if (scale == "per_frame") return {{"depth.scaling", "oracle"}};
  return {};
}

const std::vector<std::string>& AblationGroups() {
  static const std::vector<std::string> groups = {"masks", "keypoints", "depth", "scale",
                                                  "features"};
  return groups;
}

std::vector<std::string> ParseAblationGroups(const std::string& csv) {
  if (csv.empty()) return AblationGroups();
  std::vector<std::string> groups;
  std::stringstream s(csv);
  std::string g;
  while (std::getline(s, g, ',')) {
    if (g.empty()) continue;
    if (std::find(AblationGroups().begin(), AblationGroups().end(), g) == AblationGroups().end()) {
      throw ConfigError("--only", "unknown ablation group '" + g +
                                      "' (masks, keypoints, depth, scale, features)");
    }
    if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
  }
  if (groups.empty()) throw ConfigError("--only", "names no group");
  return groups;
}

const std::vector<double>& AblationClipThresholds() {
  static const std::vector<double> thresholds = {3.0, 5.0, 7.5, 10.0, 15.0};
  return thresholds;
}

const std::vector<int>& AblationFeatureBudgets() {
  static const std::vector<int> budgets = {1000, 2000, 3000};
  return budgets;
}

AblationPlan PlanAblation(const DatasetFacts& facts, const std::vector<std::string>& groups) {
  Planner planner(facts);
  planner.Baseline();
  for (const std::string& group : AblationGroups()) {  // table order, whatever order was asked
    if (std::find(groups.begin(), groups.end(), group) == groups.end()) continue;
    if (group == "masks") planner.Masks();
    if (group == "keypoints") planner.Keypoints();
    if (group == "depth") planner.Depth();
    if (group == "scale") planner.Scale();
    if (group == "features") planner.Features();
  }
  return planner.Take();
}

std::vector<BatchJob> AblationJobs(const AblationPlan& plan, const std::string& dataset, int runs,
                                   const std::vector<std::string>& extra_args,
                                   const fs::path& base_config, const fs::path& out_root) {
  std::vector<BatchJob> jobs;
  for (const AblationSetting& s : plan.settings) {
    for (int k = 1; k <= runs; ++k) {
      BatchJob job;
      job.name = s.Slug() + "/run" + std::to_string(k);
      job.out_dir = out_root / job.name;
      job.run_args = {"--dataset", dataset};
      const std::vector<std::string> args = s.RunArgs();
      job.run_args.insert(job.run_args.end(), args.begin(), args.end());
      job.run_args.insert(job.run_args.end(), extra_args.begin(), extra_args.end());
      job.base_config = base_config;
      job.overrides = s.Overrides();
      jobs.push_back(std::move(job));
    }
  }
  return jobs;
}

std::string FormatAblationMarkdown(const AblationPlan& plan, const std::vector<RunStats>& stats,
                                   const std::string& dataset, int runs) {
  std::vector<std::vector<std::string>> rows;
  for (const AblationRow& r : plan.rows) {
    if (!r.setting) {
      rows.push_back({r.group, r.label, "-", "-", "-", "-", "-", r.paper, r.note});
      continue;
    }
    const RunStats& st = stats.at(*r.setting);
    std::string note = r.note;
    if (!st.first_error.empty()) note += (note.empty() ? "" : "; ") + st.first_error;
    rows.push_back({r.group, r.label, std::to_string(st.ok) + "/" + std::to_string(st.runs),
                    AteCell(st), AteCell(st, true),
                    NumberCell(st.median_sim3_scale, kScaleDecimals),
                    NumberCell(st.median_fps, kFpsDecimals), r.paper, note});
  }
  std::string md =
      "## Ablations on " + dataset + "\n\nMedian ATE RMSE (m) over " + std::to_string(runs) +
      " run(s); X = every run failed. Baseline: " + plan.baseline.Slug() +
      ". Paper numbers are on fr3/walking_xyz (tab:runtime_profile, tab:depth_ablation_full) "
      "or the mean of eight fr1 per-sequence median ATEs (tab:feature_budget), with "
      "DepthAnythingV2 (DAv2) "
      "unless named.\n\n";
  md += MarkdownTable({"Group", "Configuration", "Runs ok", "ATE se3 (m)", "ATE sim3 (m)",
                       "Sim3 scale", "FPS", "Paper (m)", "Note"},
                      rows);
  if (!plan.notes.empty()) md += "\n";
  for (const std::string& note : plan.notes) md += "- " + note + "\n";
  return md;
}

nlohmann::json AblationToJson(const AblationPlan& plan, const std::vector<RunStats>& stats,
                              const std::string& dataset) {
  nlohmann::json j = {
      {"dataset", dataset}, {"baseline", plan.baseline.Slug()}, {"notes", plan.notes}};
  j["rows"] = nlohmann::json::array();
  for (const AblationRow& r : plan.rows) {
    nlohmann::json row = {
        {"group", r.group}, {"label", r.label}, {"paper", r.paper}, {"note", r.note}};
    if (r.setting) {
      row["setting"] = plan.settings[*r.setting].Slug();
      row["stats"] = stats.at(*r.setting).ToJson();
    }
    j["rows"].push_back(row);
  }
  return j;
}

}  // namespace dropd::app
