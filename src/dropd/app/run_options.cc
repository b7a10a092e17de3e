#include "dropd/app/run_options.h"

#include <cmath>
#include <sstream>

#include "dropd/core/camera_presets.h"
#include "dropd/core/errors.h"
#include "dropd/slam/depth_prior_preset.h"
#include "dropd/slam/depth_scale_estimator.h"

namespace dropd::app {

void AddRunFlags(CLI::App* cmd, RunFlags* f) {
  cmd->add_option("--dataset", f->dataset, "TUM RGB-D folder, image folder, video file or camera index");
  cmd->add_option("--config", f->config, "YAML config (docs/configuration.md)");
  cmd->add_option("--out", f->out, "Output folder")->capture_default_str();
  cmd->add_flag("--overwrite", f->overwrite, "Replace an earlier run's results in --out");
  cmd->add_option("--depth", f->depth, "sensor | fastdepth | MODEL_PATH (.onnx/.pt) | simulated[:PRESET]");
  cmd->add_option("--keypoints", f->keypoints, "keynet | orb");
  cmd->add_option("--masks", f->masks, "yolo | selfie | none | gt (rendered masks of synthetic sequences) | a YOLO-seg .onnx/.pt");
  cmd->add_option("--features", f->features, "Feature budget per frame (e.g. 1000, 2000, 3000)");
  cmd->add_option("--camera", f->camera, "Camera preset (tum_fr1, tum_fr2, tum_fr3, tum_ros_default)");
  cmd->add_option("--depth-scale", f->depth_scale,
                  "auto | raw | global | map_consistent (back-end depth scale)");
  cmd->add_option("--depth-prior", f->depth_prior, "doubt | fixed | orbslam3 (how the back end weighs depth)");
  cmd->add_option("--global-scale", f->global_scale, "Depth scale factor for --depth-scale global");
  cmd->add_option("--d-max", f->d_max, "Reject predicted depth beyond this many metres");
  cmd->add_option("--loop-closing", f->loop_closing, "on | off");
  cmd->add_option("--save-map", f->save_map, "Write the final map to this file");
  cmd->add_option("--load-map", f->load_map, "Start from a saved map");
  cmd->add_flag("--localization", f->localization, "Track against the loaded map without changing it");
  cmd->add_option("--max-frames", f->max_frames, "Process at most this many frames");
  cmd->add_flag("--sequential", f->sequential, "Deterministic single-threaded mode");
  cmd->add_flag("--live", f->live,
                "Live: frames arrive at their timestamps' pace (a camera at its own) and are "
                "dropped, not queued, while the pipeline is busy; prints the sustained rate");
  cmd->add_option("--live-rate", f->live_rate,
                  "--live replay speed x the timestamps' rate (1 = real time, 0 = as fast as the "
                  "source)");
  cmd->add_flag("--json", f->json, "Print metrics.json to stdout instead of a summary");
  cmd->add_flag("--report", f->report, "Also write a self-contained report.html (docs/report.md)");
}

RunConfig ResolveRunConfig(const RunFlags& f) {
  RunConfig c = LoadRunConfig(f.config, f.depth_prior);
  if (!f.dataset.empty()) c.dataset = f.dataset;
  if (f.depth) c.depth.model = *f.depth;
  if (f.keypoints) c.keypoints.detector = *f.keypoints;
  if (f.masks) c.segmentation.model = *f.masks;
  if (f.features) {
    if (*f.features < 1) throw ConfigError("keypoints.budget", "--features must be positive");
    c.keypoints.budget = *f.features;
  }
  if (f.camera) c.camera = CameraPreset(*f.camera);
  if (f.depth_scale) c.slam.tracking.depth_scale.mode = slam::ParseDepthScaleMode(*f.depth_scale);
  if (f.global_scale) c.slam.tracking.depth_scale.global_factor = *f.global_scale;
  if (f.d_max) {
    perception::DepthRangeOptions range = c.depth.range.value_or(perception::DepthRangeOptions{});
    range.d_max = static_cast<float>(*f.d_max);
    c.depth.range = range;
  }
  if (f.max_frames) {
    if (*f.max_frames < 0) throw ConfigError("run.max_frames", "--max-frames must be >= 0");
    c.max_frames = static_cast<std::size_t>(*f.max_frames);
  }
  if (f.loop_closing) {
    if (*f.loop_closing != "on" && *f.loop_closing != "off") {
      throw ConfigError("slam.loop.enabled", "--loop-closing expects on|off, got '" + *f.loop_closing + "'");
    }
    c.slam.loop.enabled = *f.loop_closing == "on";
  }
  if (f.load_map) c.slam.load_map = *f.load_map;
  if (f.localization) {
    if (c.slam.load_map.empty()) throw ConfigError("slam.localization_only", "--localization needs --load-map");
    c.slam.localization_only = true;
  }
  if (f.live_rate) {
    if (!(*f.live_rate >= 0.0) || !std::isfinite(*f.live_rate)) {
      throw ConfigError("run.live_rate", "--live-rate must be a finite number >= 0");
    }
    if (!f.live && !c.live) throw ConfigError("run.live_rate", "--live-rate needs --live");
    c.live_rate = *f.live_rate;
  }
  if (f.live) c.live = true;
  if (f.sequential && c.live) {
    throw ConfigError("run.live", "--live drops frames by timing, --sequential is deterministic: "
                                  "choose one");
  }
  if (f.sequential) {
    c.slam.threaded = false;
    c.frontend.num_threads = 0;
    c.pipelined = false;
  }
  c.slam.Check();
  return c;
}

std::string FormatRunSummary(const nlohmann::json& m, const std::filesystem::path& out_dir) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << "DropD-SLAM run on " << m.value("sequence", std::string("?")) << "\n";
  s << "  frames " << m["frames"] << ", tracked " << m["tracked_frames"] << ", lost "
    << m["lost_frames"] << ", keyframes " << m["keyframes"] << ", map points " << m["map_points"]
    << "\n";
  if (m.value("unusable_frames", 0) > 0) {
    s << "  skipped " << m["unusable_frames"]
      << " unusable frame(s), the first: " << m.value("first_frame_error", std::string("?"))
      << "\n";
  }
  s << "  speed " << m.value("fps", 0.0) << " FPS";
  if (m.contains("timing") && m["timing"].contains("frontend_total") && !m["timing"]["frontend_total"].is_null()) {
    s << " (front end median " << m["timing"]["frontend_total"].value("median_ms", 0.0) << " ms";
    if (m["timing"].contains("tracking") && !m["timing"]["tracking"].is_null()) {
      s << ", tracking median " << m["timing"]["tracking"].value("median_ms", 0.0) << " ms";
    }
    s << ")";
  }
  s << "\n";
  if (m.contains("live")) {
    const nlohmann::json& live = m["live"];
    s << "  live: sustained " << live.value("sustained_fps", 0.0) << " FPS, processed "
      << live["frames_processed"] << " of " << live["frames_in"] << " frames ("
      << live["frames_dropped"] << " dropped), input " << live.value("input_fps", 0.0)
      << " FPS\n";
  }
  s.precision(4);
  if (m.contains("ate_se3")) {
    s << "  ATE RMSE se3 " << m["ate_se3"].value("rmse", 0.0) << " m, sim3 "
      << m["ate_sim3"].value("rmse", 0.0) << " m (scale " << m["ate_sim3"].value("scale", 1.0)
      << ", " << m["ate_se3"]["pairs"] << " pairs)\n";
  } else if (m.contains("evaluation_note")) {
    s << "  no ATE: " << m["evaluation_note"].get<std::string>() << "\n";
  }
  s << "  results in " << out_dir.string() << "\n";
  return s.str();
}

}  // namespace dropd::app
