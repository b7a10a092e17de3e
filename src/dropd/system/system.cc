#include "dropd/system/system.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <stdexcept>

#include "dropd/core/errors.h"
#include "dropd/system/tracking_pipeline.h"

namespace dropd {
namespace {

constexpr const char* kInputName = "dropd::System";

std::string SizeText(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

RunConfig ForLibrary(RunConfig config, bool sequential) {
  config.frontend.keep_color = true;  // MapPoints() reports colours
  if (sequential) {
    config.slam.threaded = false;
    config.frontend.num_threads = 0;
  }
  return config;
}

PinholeCamera ResolveCamera(const RunConfig& config, const std::optional<PinholeCamera>& camera) {
  if (camera) return *camera;
  if (config.camera) return *config.camera;
  const std::string where = config.source_file.empty() ? "the default config" : config.source_file;
  throw ConfigError("camera",
                    "no camera: pass one to dropd::System or give camera.preset, "
                    "camera.settings or the intrinsics in " +
                        where);
}

std::unique_ptr<TrackingPipeline> MakePipeline(const RunConfig& config,
                                               const std::optional<PinholeCamera>& camera) {
  InputTraits input;
  input.name = kInputName;
  input.has_depth = true;  // TrackRGBD brings it; each call is checked against the config
  input.has_instance_masks = false;
  return std::make_unique<TrackingPipeline>(config, ResolveCamera(config, camera), input);
}

}  // namespace

void System::Options::Check() const {
  if (camera) camera->Check();
}

System::System(const Options& options) {
  options.Check();
  RunConfig config = ForLibrary(LoadRunConfig(options.config_file), options.sequential);
  config.slam.Check();
  pipeline_ = MakePipeline(config, options.camera);
}

System::System(const std::string& config_file, const PinholeCamera& camera)
    : System(Options{config_file, camera, false}) {}

System::System(const RunConfig& config, const std::optional<PinholeCamera>& camera) {
  const RunConfig adapted = ForLibrary(config, /*sequential=*/false);
  adapted.slam.Check();
  pipeline_ = MakePipeline(adapted, camera);
}

System::~System() { Shutdown(); }

void System::CheckFrame(const cv::Mat& bgr, const cv::Mat* depth, double timestamp) const {
  const PinholeCamera& cam = pipeline_->camera();
  if (bgr.empty()) throw InputError("image", "is empty");
  if (bgr.type() != CV_8UC3 && bgr.type() != CV_8UC1) {
    throw InputError("image", "must be 8-bit with 3 channels (BGR) or 1 (gray), got " +
                                  std::to_string(bgr.channels()) + " channel(s) of depth code " +
                                  std::to_string(bgr.depth()));
  }
  if (bgr.cols != cam.width() || bgr.rows != cam.height()) {
    throw InputError("image", "is " + SizeText(bgr) + " but the camera is " +
                                  std::to_string(cam.width()) + "x" + std::to_string(cam.height()));
  }
  if (depth != nullptr) {
    if (depth->type() != CV_32FC1) {
      throw InputError("depth",
                       "must be CV_32FC1 in metres (convert 16-bit depth PNGs with "
                       "convertTo(d, CV_32F, 1.0 / depth_factor))");
    }
    if (depth->size() != bgr.size()) {
      throw InputError("depth", "is " + SizeText(*depth) + " but the image is " + SizeText(bgr));
    }
  }
  if (!std::isfinite(timestamp)) throw InputError("timestamp", "must be finite");
  if (last_timestamp_ && !(timestamp > *last_timestamp_)) {
    throw InputError("timestamp",
                     "must increase from frame to frame: " + std::to_string(timestamp) + " after " +
                         std::to_string(*last_timestamp_));
  }
}

TrackResult System::TrackMonocular(const cv::Mat& bgr, double timestamp) {
  if (pipeline_->depth_reads_input()) {
    throw ConfigError("depth.model", "'" + depth_name() +
                                         "' reads a depth image: call TrackRGBD, or choose a "
                                         "depth network for TrackMonocular");
  }
  return Track(bgr, nullptr, timestamp);
}

TrackResult System::TrackRGBD(const cv::Mat& bgr, const cv::Mat& depth, double timestamp) {
  if (!pipeline_->depth_reads_input()) {
    throw ConfigError("depth.model", "'" + depth_name() +
                                         "' predicts depth from the colour image and would ignore "
                                         "the depth image: call TrackMonocular, or set "
                                         "depth.model: sensor");
  }
  return Track(bgr, &depth, timestamp);
}

TrackResult System::Track(const cv::Mat& bgr, const cv::Mat* depth, double timestamp) {
  if (shut_down_)
    throw std::logic_error("dropd::System: Track after Shutdown() (LoadMap restarts it)");
  CheckFrame(bgr, depth, timestamp);
  io::InputFrame input;
  input.index = next_index_;
  input.timestamp = timestamp;
  input.image = bgr;
  if (depth != nullptr) {
    input.depth = *depth;
    input.depth_timestamp = timestamp;
  }
  const frontend::FeatureFrame features = pipeline_->frontend().Process(input);
  const slam::TrackingResult tracked = pipeline_->slam().Track(features);
  if (tracked.wants_depth) pipeline_->frontend().RequestDepth();
  ++next_index_;
  last_timestamp_ = timestamp;
  state_ = tracked.state;
  TrackResult result;
  result.state = tracked.state;
  if (tracked.tracked()) result.T_world_cam = tracked.T_world_cam;
  result.matches = tracked.matches;
  result.inliers = tracked.inliers;
  result.keyframe = tracked.new_keyframe != nullptr;
  result.method = tracked.method;
  result.frame_error = features.error;
  return result;
}

io::Trajectory System::Trajectory() const { return pipeline_->slam().CameraTrajectory(); }

io::Trajectory System::KeyFrameTrajectory() const { return pipeline_->slam().KeyFrameTrajectory(); }

std::vector<MapPointInfo> System::MapPoints() const { return pipeline_->slam().MapPoints(); }

std::size_t System::NumKeyFrames() const { return pipeline_->slam().NumKeyFrames(); }

void System::SaveMap(const std::filesystem::path& path) {
  slam::SlamSystem& slam = pipeline_->slam();
  // Keyframes still queued for mapping would be saved half-mapped; the threads keep running.
  if (!shut_down_ && slam.options().threaded && !slam.localization_only()) {
    slam.local_mapper().WaitUntilIdle();
    if (slam.loop_closer() != nullptr) slam.loop_closer()->WaitUntilIdle();
  }
  slam.SaveMap(path);
}

void System::LoadMap(const std::filesystem::path& path, bool localization_only) {
  pipeline_->RestartSlam(path.string(), localization_only);
  state_ = TrackingState::kNotInitialized;
  last_timestamp_.reset();
  shut_down_ = false;
}

void System::Shutdown() {
  if (shut_down_) return;
  pipeline_->slam().Finish();
  shut_down_ = true;
}

const PinholeCamera& System::camera() const { return pipeline_->camera(); }

const std::string& System::depth_name() const { return pipeline_->depth_name(); }

const std::string& System::segmenter_name() const { return pipeline_->segmenter_name(); }

bool System::needs_depth_input() const { return pipeline_->depth_reads_input(); }

}  // namespace dropd
