#pragma once

// The per-frame half of a DropD pipeline: the three perception modules (networks, sensor depth, or
// the simulator's depth model and ground-truth masks), the front end that fuses them and the SLAM
// back end, assembled from a RunConfig for one camera. `dropd run` adds an input sequence to it
// (app/pipeline.h); dropd::System (system.h) feeds it frames from a caller. Keeping the assembly in
// one place means a library user gets exactly the modules the CLI would build from the same file.

#include <memory>
#include <string>

#include "dropd/core/pinhole_camera.h"
#include "dropd/frontend/frontend.h"
#include "dropd/slam/slam_system.h"
#include "dropd/system/run_config.h"

namespace dropd {

// What the frames will carry, so configurations that cannot work are refused before any model is
// loaded (a sensor-depth run on images without depth would otherwise track nothing, silently).
struct InputTraits {
  std::string name;                 // names the input in error messages and logs
  bool has_depth = false;           // frames carry InputFrame::depth
  bool has_instance_masks = false;  // frames carry rendered instance masks (synthetic sequences)
};

class TrackingPipeline {
 public:
  // Throws ConfigError / InputError / ModelError with a message naming what is wrong.
  TrackingPipeline(const RunConfig& config, const PinholeCamera& camera, const InputTraits& input);
  ~TrackingPipeline();
  TrackingPipeline(const TrackingPipeline&) = delete;
  TrackingPipeline& operator=(const TrackingPipeline&) = delete;

  // Finishes the current back end and starts a new one from the map file `load_map` ("" = an empty
  // map). The front end and its models are kept. Throws InputError for an unusable map file.
  void RestartSlam(const std::string& load_map, bool localization_only);

  const PinholeCamera& camera() const { return camera_; }
  frontend::Frontend& frontend() { return *frontend_; }
  slam::SlamSystem& slam() { return *slam_; }
  const slam::SlamSystem& slam() const { return *slam_; }
  const std::string& depth_name() const { return depth_name_; }
  bool depth_is_sensor() const { return depth_is_sensor_; }
  // True when depth comes from InputFrame::depth (sensor, or the simulator's error model applied
  // to the exact depth) rather than being predicted from the colour image.
  bool depth_reads_input() const { return depth_reads_input_; }
  const std::string& segmenter_name() const { return segmenter_name_; }

 private:
  PinholeCamera camera_;
  slam::SystemOptions slam_options_;
  std::unique_ptr<frontend::Frontend> frontend_;
  std::unique_ptr<slam::SlamSystem> slam_;
  std::string depth_name_;
  std::string segmenter_name_;
  bool depth_is_sensor_ = false;
  bool depth_reads_input_ = false;
};

}  // namespace dropd
