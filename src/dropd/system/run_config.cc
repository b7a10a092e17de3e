#include "dropd/system/run_config.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>

#include "dropd/system/perception_config.h"
#include "dropd/system/slam_config.h"
#include "dropd/io/camera_config.h"
#include "dropd/sim/depth_error_model.h"
#include "dropd/slam/depth_prior_preset.h"
#include "dropd/slam/depth_scale_estimator.h"

namespace dropd {
namespace {

void ReadRunBlock(const YamlReader& y, RunConfig* c) {
  y.Read("dataset.source", &c->dataset);
  int start = 0;
  if (y.Read("run.start_frame", &start)) {
    if (start < 0) throw ConfigError("run.start_frame", "must be >= 0");
    c->start_frame = static_cast<std::size_t>(start);
  }
  int max_frames = 0;
  if (y.Read("run.max_frames", &max_frames)) {
    if (max_frames < 0) throw ConfigError("run.max_frames", "must be >= 0 (0 = all)");
    c->max_frames = static_cast<std::size_t>(max_frames);
  }
  y.Read("run.pipelined", &c->pipelined);
  y.Read("run.flush_every_frames", &c->flush_every_frames);
  if (c->flush_every_frames < 1) throw ConfigError("run.flush_every_frames", "must be >= 1");
  y.Read("run.live", &c->live);
  y.Read("run.live_rate", &c->live_rate);
  if (!(c->live_rate >= 0.0) || !std::isfinite(c->live_rate)) {
    throw ConfigError("run.live_rate", "must be a finite number >= 0 (0 = as fast as the source)");
  }
}

}  // namespace

namespace {
constexpr const char* kDepthErrorPrefix = "depth_error.";

bool HasKeyUnder(const YamlReader& yaml, const std::string& prefix) {
  for (const std::string& key : yaml.Keys()) {
    if (key.rfind(prefix, 0) == 0) return true;
  }
  return false;
}
}  // namespace

RunConfig LoadRunConfig(const std::string& path,
                        const std::optional<std::string>& depth_prior_preset) {
  RunConfig config;
  if (path.empty()) {
    if (depth_prior_preset) {
      slam::ApplyDepthPriorPreset(*depth_prior_preset, &config.slam.depth_noise,
                                  &config.slam.tracking.depth_reliability);
    }
    return config;
  }
  const YamlReader yaml = YamlReader::FromFile(path);
  config.source_file = path;
  ReadRunBlock(yaml, &config);
  config.sequence = io::ReadSequenceOptions(yaml, "dataset");
  config.camera = io::ReadCameraBlock(yaml, "camera");
  ReadPerceptionOptions(yaml, &config);
  ReadSlamOptions(yaml, &config.slam, depth_prior_preset);
  config.eval = eval::ReadAteOptions(yaml, "eval");
  if (HasKeyUnder(yaml, kDepthErrorPrefix)) {
    // Validated (and marked as read) now against the file's preset; applied in the Pipeline.
    sim::DepthErrorModel::FromYaml(yaml, kDepthErrorPrefix,
                                   sim::DepthErrorModel::Preset(config.simulated_preset));
    config.depth_error_overrides = std::make_shared<const YamlReader>(yaml);
  }
  const auto unused = yaml.UnusedKeys();
  if (!unused.empty()) {
    std::string list;
    for (const auto& key : unused) list += (list.empty() ? "" : ", ") + key;
    throw ConfigError(unused.front(), "unknown key(s) in " + path + ": " + list +
                                          " (see docs/configuration.md)");
  }
  return config;
}

nlohmann::json RunConfigToJson(const RunConfig& c) {
  nlohmann::json j;
  j["dataset"] = c.dataset;
  j["config_file"] = c.source_file;
  j["run"] = {{"start_frame", c.start_frame},
              {"max_frames", c.max_frames},
              {"pipelined", c.pipelined},
              {"live", c.live},
              {"live_rate", c.live_rate}};
  if (c.camera) j["camera"] = c.camera->ToString();
  j["depth"] = {{"model", c.depth.model},
                {"scaling", c.depth.scaling.strategy},
                {"global_scale", c.depth.scaling.global_scale},
                {"simulated_preset", c.simulated_preset}};
  if (c.depth.range) {
    j["depth"]["d_min"] = c.depth.range->d_min;
    j["depth"]["d_max"] = c.depth.range->d_max;
    j["depth"]["range_mode"] = c.depth.range->mode;
  }
  j["keypoints"] = {{"detector", c.keypoints.detector},
                    {"budget", c.keypoints.budget},
                    {"keynet_nms_size", c.keypoints.keynet.nms_size},
                    {"keynet_score_scale", c.keypoints.keynet.score_scale},
                    {"keynet_num_threads", c.keypoints.keynet.num_threads},
                    {"selection", c.keypoints.selection.mode}};
  j["segmentation"] = {{"model", c.segmentation.model}};
  j["masking"] = {{"dynamic_classes", c.masking.dynamic_classes},
                  {"dilation_radius_px", c.masking.dilation_radius_px}};
  j["frontend"] = {{"num_threads", c.frontend.num_threads},
                   {"segmentation_every", c.frontend.segmentation_every},
                   {"carried_mask_growth_px", c.frontend.carried_mask_growth_px},
                   {"async_segmentation", c.frontend.async_segmentation},
                   {"depth_every", c.frontend.depth_every},
                   {"stagger_depth", c.frontend.stagger_depth}};
  const auto& s = c.slam;
  j["slam"] = {
      {"threaded", s.threaded},
      {"background_niceness", s.background_niceness},
      {"depth_scale_mode", slam::DepthScaleModeName(s.tracking.depth_scale.mode)},
      {"depth_scale_global_factor", s.tracking.depth_scale.global_factor},
      {"depth_scale_smoothing", s.tracking.depth_scale.smoothing},
      {"depth_scale_follow_after_travel", s.tracking.depth_scale.follow_after_travel},
      {"depth_scale_follow_from_start_relative_sigma",
       s.tracking.depth_scale.follow_from_start_relative_sigma},
      {"close_depth_on_raw", s.tracking.close_depth_on_raw},
      {"pose_depth_residuals", s.tracking.pose_depth_residuals},
      {"pose_depth_scale_log_sigma", s.tracking.pose.depth_scale_log_sigma},
      {"local_ba", s.mapping.local_ba},
      {"depth_priors", s.mapping.ba.use_depth_priors},
      {"sensor_depth_sigma", {s.depth_noise.sensor_min_sigma, s.depth_noise.sensor_quadratic}},
      {"predicted_depth_sigma",
       {s.depth_noise.predicted_min_sigma, s.depth_noise.predicted_relative}},
      {"predicted_depth_sigma_from_model", s.depth_noise.predicted_relative_from_model},
      {"depth_weighting", slam::DepthWeightingName(s.depth_noise.weighting)},
      {"depth_loss", slam::DepthPriorLossName(s.depth_noise.loss)},
      {"depth_cauchy_scale", s.depth_noise.cauchy_scale},
      {"predicted_depth_correlation", s.depth_noise.predicted_correlation},
      {"depth_reliability", s.tracking.depth_reliability.enabled},
      {"motion_check", s.tracking.motion_check.enabled},
      {"static_instances", s.static_instances.enabled}};
  j["eval"] = {{"max_difference", c.eval.max_difference}, {"offset", c.eval.offset}};
  return j;
}

void LogRunConfig(const RunConfig& config) {
  const nlohmann::json j = RunConfigToJson(config);
  for (const auto& [section, value] : j.items()) spdlog::info("config {}: {}", section, value.dump());
}

}  // namespace dropd
