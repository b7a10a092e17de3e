#pragma once

// The SLAM back end behind one object: feed it the front end's FeatureFrames in time order and read
// back poses, trajectories and the map. It owns the map, the tracker and local mapping (inline in
// sequential mode, or on a second thread), and routes new keyframes to local mapping and to any
// installed keyframe consumer (loop closing).

#include <functional>
#include <memory>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/frontend/feature_frame.h"
#include "dropd/io/trajectory.h"
#include "dropd/slam/local_mapper.h"
#include "dropd/slam/map.h"
#include "dropd/slam/system_options.h"
#include "dropd/slam/tracker.h"

namespace dropd::slam {

struct MapPointExport {
  Vec3d position;
  cv::Vec3b color;  // BGR
  int observations = 0;
};

class SlamSystem {
 public:
  SlamSystem(const SystemOptions& options, const PinholeCamera& camera, bool depth_is_sensor);
  ~SlamSystem();
  SlamSystem(const SlamSystem&) = delete;
  SlamSystem& operator=(const SlamSystem&) = delete;

  // Tracks one frame. A frame the front end could not process (frame.ok() false) is recorded as
  // lost and the system carries on with the next one.
  TrackingResult Track(const frontend::FeatureFrame& frame);

  // Waits for local mapping to finish its queue (and stops the mapping thread).
  void Finish();

  // Every tracked frame (lost ones are skipped), with poses following all map corrections.
  io::Trajectory CameraTrajectory() const;
  io::Trajectory KeyFrameTrajectory() const;
  std::vector<MapPointExport> MapPoints() const;
  std::size_t NumKeyFrames() const;
  std::size_t NumMapPoints() const;

  Map& map() { return map_; }
  Tracker& tracker() { return *tracker_; }
  LocalMapper& local_mapper() { return *mapper_; }
  const PinholeCamera& camera() const { return camera_; }
  const ScalePyramid& pyramid() const { return pyramid_; }
  const SystemOptions& options() const { return options_; }

  // Called with every keyframe after local mapping (e.g. the loop closer). Set before tracking.
  void SetKeyFrameConsumer(std::function<void(KeyFrame*)> consumer);

 private:
  SystemOptions options_;
  PinholeCamera camera_;
  ImageBounds bounds_;
  ScalePyramid pyramid_;
  Map map_;
  std::unique_ptr<Tracker> tracker_;
  std::unique_ptr<LocalMapper> mapper_;
  bool finished_ = false;
};

}  // namespace dropd::slam
