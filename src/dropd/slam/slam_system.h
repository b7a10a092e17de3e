#pragma once

// The SLAM back end behind one object: feed it the front end's FeatureFrames in time order and read
// back poses, trajectories and the map. It owns the map, the tracker, local mapping and loop
// closing (inline in sequential mode, each on its own thread otherwise), the place-recognition
// vocabulary and keyframe database, and the relocaliser the tracker falls back on.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/frontend/feature_frame.h"
#include "dropd/io/trajectory.h"
#include "dropd/slam/keyframe_database.h"
#include "dropd/slam/local_mapper.h"
#include "dropd/slam/loop_closer.h"
#include "dropd/slam/map.h"
#include "dropd/slam/relocalizer.h"
#include "dropd/slam/system_options.h"
#include "dropd/slam/tracker.h"
#include "dropd/slam/vocabulary.h"

namespace dropd::slam {

struct MapPointExport {
  Vec3d position;
  cv::Vec3b color;  // BGR
  int observations = 0;
};

class SlamSystem {
 public:
  // `vocabulary` may be null: it is then loaded or built as options.vocabulary says (only when
  // loop closing or relocalisation is on).
  SlamSystem(const SystemOptions& options, const PinholeCamera& camera, bool depth_is_sensor,
             std::shared_ptr<const Vocabulary> vocabulary = nullptr);
  ~SlamSystem();
  SlamSystem(const SlamSystem&) = delete;
  SlamSystem& operator=(const SlamSystem&) = delete;

  // Tracks one frame. A frame the front end could not process (frame.ok() false) is recorded as
  // lost and the system carries on with the next one.
  TrackingResult Track(const frontend::FeatureFrame& frame);

  // Waits for local mapping and loop closing (global BA included) to finish and stops their
  // threads.
  void Finish();
  // Factor the finished map was rescaled by to the network's scale (map_scale_anchor.h); 1 = none.
  double scale_correction() const { return scale_correction_; }

  // Every tracked frame of the largest map (lost frames, and frames of maps never merged into it,
  // are skipped), with poses following all map corrections.
  io::Trajectory CameraTrajectory() const;
  // Frames tracked in maps other than the one CameraTrajectory reports.
  std::size_t FramesOutsideMainMap() const;
  io::Trajectory KeyFrameTrajectory() const;
  std::vector<MapPointExport> MapPoints() const;
  std::size_t NumKeyFrames() const;
  std::size_t NumMapPoints() const;

  // Writes the map (versioned, checksummed; slam/map_serializer.h). Call after Finish().
  void SaveMap(const std::filesystem::path& path) const;
  bool localization_only() const { return options_.localization_only; }

  Map& map() { return *map_; }
  Tracker& tracker() { return *tracker_; }
  LocalMapper& local_mapper() { return *mapper_; }
  LoopCloser* loop_closer() { return loop_closer_.get(); }
  Relocalizer* relocalizer() { return relocalizer_.get(); }
  KeyFrameDatabase* keyframe_database() { return database_.get(); }
  const PinholeCamera& camera() const { return camera_; }
  const ScalePyramid& pyramid() const { return pyramid_; }
  const SystemOptions& options() const { return options_; }

  // Called with every keyframe after local mapping and loop detection. Set before tracking.
  void SetKeyFrameConsumer(std::function<void(KeyFrame*)> consumer) { consumer_ = std::move(consumer); }

 private:
  void OnKeyFrameMapped(KeyFrame* keyframe);
  // After tracking: the static-instance verdicts of the frame, with the tracked pose.
  void UpdateStaticInstances(const frontend::FeatureFrame& frame, const std::vector<int>& released,
                             TrackingResult* result);
  int MainComponent() const;  // requires the map lock
  void AnchorScale();         // requires the map lock

  SystemOptions options_;
  bool depth_is_sensor_;
  PinholeCamera camera_;
  ImageBounds bounds_;
  ScalePyramid pyramid_;
  std::unique_ptr<Map> map_;
  std::shared_ptr<const Vocabulary> vocabulary_;
  std::unique_ptr<KeyFrameDatabase> database_;
  std::unique_ptr<Tracker> tracker_;
  std::unique_ptr<LocalMapper> mapper_;
  std::unique_ptr<LoopCloser> loop_closer_;
  std::unique_ptr<Relocalizer> relocalizer_;
  std::optional<StaticInstanceGate> static_gate_;  // slam.static_instances.enabled
  std::function<void(KeyFrame*)> consumer_;
  bool finished_ = false;
  double scale_correction_ = 1.0;
};

}  // namespace dropd::slam
