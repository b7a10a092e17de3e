#pragma once

// dropd::System: DropD-SLAM as a library, the small and stable interface that programs embedding
// the system use (the role ORB-SLAM3's System class plays there). Construct it from a run config
// file and a camera, hand it frames in time order (TrackMonocular for colour only, TrackRGBD with
// a depth image), and read back the pose of every frame, the trajectory and the map. It builds the
// same perception modules, front end and back end as `dropd run` from the same file, so a config
// tuned with the CLI behaves identically here. Not thread-safe: call it from one thread (mapping
// and loop closing still run on their own threads unless `sequential` is set). docs/api.md.

#include <opencv2/core.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/rigid3d.h"
#include "dropd/io/trajectory.h"
#include "dropd/slam/slam_system.h"
#include "dropd/slam/tracking_state.h"
#include "dropd/system/run_config.h"

namespace dropd {

class TrackingPipeline;

using TrackingState = slam::TrackingState;  // kNotInitialized, kOk, kWeak, kLost
using MapPointInfo = slam::MapPointExport;  // position (world), colour (BGR), observations

// The outcome of one Track call. A lost frame is an expected outcome, not an error: its state is
// kLost (or kNotInitialized before the map exists) and it has no pose.
struct TrackResult {
  TrackingState state = TrackingState::kNotInitialized;
  std::optional<Rigid3d> T_world_cam;  // set when state is kOk or kWeak
  int matches = 0;
  int inliers = 0;
  bool keyframe = false;    // the frame became a keyframe
  std::string method;       // "init", "motion_model", "reference_keyframe", "relocalisation"
  std::string frame_error;  // why the front end could not use the frame ("" when it could)

  bool tracked() const { return T_world_cam.has_value(); }
};

class System {
 public:
  struct Options {
    std::string config_file;  // YAML run config (docs/configuration.md); "" = built-in defaults
    // The camera of the images; unset: the config's camera.* block (ConfigError if it has none).
    std::optional<PinholeCamera> camera;
    // Deterministic single-threaded mode, as `dropd run --sequential` (front-end modules in order,
    // mapping and loop closing inline in Track). Default: mapping on its own thread.
    bool sequential = false;

    void Check() const;  // ConfigError "camera.*" for an invalid camera
  };

  // Throws ConfigError / InputError / ModelError with the same messages as `dropd run`.
  explicit System(const Options& options);
  System(const std::string& config_file, const PinholeCamera& camera);
  // From an already loaded (and possibly edited) config; config.camera is used when `camera` is
  // unset. config.dataset and the run.* keys are ignored.
  System(const RunConfig& config, const std::optional<PinholeCamera>& camera);
  ~System();  // Shutdown()
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  // `bgr`: CV_8UC3 (BGR, as cv::imread gives) or CV_8UC1, of the camera's size, in its raw
  // (distorted) pixel grid. `timestamp`: seconds, increasing from call to call. For configs whose
  // depth comes from the colour image (depth.model a network). InputError for a bad image or
  // timestamp, ConfigError when the config's depth needs a depth image (use TrackRGBD).
  TrackResult TrackMonocular(const cv::Mat& bgr, double timestamp);
  // `depth`: CV_32FC1 metres (0 = no value) of the image's size. For depth.model "sensor" (the
  // depth is used as measured) or "simulated[:preset]" (the simulator's network-error model is
  // applied to it). ConfigError when the config predicts depth from the image (use TrackMonocular).
  TrackResult TrackRGBD(const cv::Mat& bgr, const cv::Mat& depth, double timestamp);

  // State of the last tracked frame (kNotInitialized before the first).
  TrackingState state() const { return state_; }
  // Every tracked frame of the main map, with poses T_world_cam after all map corrections.
  io::Trajectory Trajectory() const;
  io::Trajectory KeyFrameTrajectory() const;
  std::vector<MapPointInfo> MapPoints() const;
  std::size_t NumKeyFrames() const;

  // Waits for mapping and loop closing to settle, then writes the map (slam/map_serializer.h).
  // Tracking may go on afterwards.
  void SaveMap(const std::filesystem::path& path);
  // Replaces the current map by a saved one (made with the same camera and depth kind); tracking
  // then relocalises against it. With `localization_only` the map is never changed. InputError for
  // a missing, corrupt or incompatible file (the current map is kept then).
  void LoadMap(const std::filesystem::path& path, bool localization_only = false);
  // Finishes mapping and loop closing (global BA included) and stops their threads. Idempotent;
  // Track afterwards throws std::logic_error until LoadMap starts a new back end.
  void Shutdown();
  bool is_shut_down() const { return shut_down_; }

  const PinholeCamera& camera() const;
  // "fastdepth", "sensor", "simulated:dav2", ... and "yolo", "none", ...
  const std::string& depth_name() const;
  const std::string& segmenter_name() const;
  // True when Track calls must bring a depth image (TrackRGBD).
  bool needs_depth_input() const;

 private:
  TrackResult Track(const cv::Mat& bgr, const cv::Mat* depth, double timestamp);
  void CheckFrame(const cv::Mat& bgr, const cv::Mat* depth, double timestamp) const;

  std::unique_ptr<TrackingPipeline> pipeline_;
  TrackingState state_ = TrackingState::kNotInitialized;
  std::size_t next_index_ = 0;
  std::optional<double> last_timestamp_;
  bool shut_down_ = false;
};

}  // namespace dropd
