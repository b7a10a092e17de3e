#include "dropd/slam/slam_system.h"

#include <spdlog/spdlog.h>

#include <map>

#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"
#include "dropd/core/thread_priority.h"
#include "dropd/slam/map_serializer.h"

namespace dropd::slam {

void SystemOptions::Check() const {
  if (keyframe_queue_capacity < 1) throw ConfigError("slam.keyframe_queue_capacity", "must be >= 1");
  CheckIntRange("slam.background_niceness", background_niceness, 0, kMaxThreadNiceness);
  if (!(pyramid_scale_factor > 1.0)) throw ConfigError("slam.pyramid_scale_factor", "must be > 1");
  if (pyramid_levels < 1 || pyramid_levels > 16) throw ConfigError("slam.pyramid_levels", "must be in [1, 16]");
  if (!(grid_cell_px >= 1.0 && grid_cell_px <= 1024.0)) throw ConfigError("slam.grid_cell_px", "must be in [1, 1024] pixels");
  tracking.Check();
  mapping.Check();
  matcher.Check();
  depth_noise.Check();
  scale_anchor.Check();
  static_instances.Check();
  relocaliser.Check();
  loop.Check();
  place_recognition.Check();
  if (NeedsVocabulary()) vocabulary.Check();
}

SlamSystem::SlamSystem(const SystemOptions& options, const PinholeCamera& camera,
                       bool depth_is_sensor, std::shared_ptr<const Vocabulary> vocabulary)
    : options_(options),
      depth_is_sensor_(depth_is_sensor),
      camera_(camera),
      bounds_(ImageBounds::FromCamera(camera)),
      pyramid_(options.pyramid_scale_factor, options.pyramid_levels),
      vocabulary_(std::move(vocabulary)) {
  options_.Check();
  camera_.Check();
  if (options_.load_map.empty()) {
    map_ = std::make_unique<Map>();
  } else {
    LoadedMap loaded = LoadMap(options_.load_map, camera_);
    map_ = std::move(loaded.map);
    spdlog::info("loaded map '{}': {} keyframes, {} points (built with depth '{}')",
                 options_.load_map, loaded.info.num_keyframes, loaded.info.num_map_points,
                 loaded.info.depth_source);
  }
  const DepthNoiseModel noise(options_.depth_noise);
  TrackerOptions tracking = options_.tracking;
  tracking.localization_only = options_.localization_only;
  tracking.pose.split_depth = noise.split();
  tracking.pose.depth_cauchy_scale = options_.depth_noise.cauchy_scale;
  tracking.pose.chi2_1d = options_.depth_noise.chi2_1d;
  // Sensor depth is metric: no free scale for it.
  if (depth_is_sensor) tracking.pose.depth_scale_log_sigma = 0.0;
  tracker_ = std::make_unique<Tracker>(tracking, map_.get(), camera_, bounds_, pyramid_,
                                       options_.matcher, noise, depth_is_sensor);
  mapper_ = std::make_unique<LocalMapper>(options_.mapping, map_.get(), camera_, bounds_, pyramid_,
                                          options_.matcher, noise, depth_is_sensor,
                                          options_.keyframe_queue_capacity);
  if (options_.NeedsVocabulary()) {
    if (!vocabulary_) {
      vocabulary_ = std::make_shared<const Vocabulary>(LoadOrBuildDefaultVocabulary(options_.vocabulary));
    }
    database_ = std::make_unique<KeyFrameDatabase>(vocabulary_.get(), options_.place_recognition);
    std::lock_guard lock(map_->mutex());
    for (KeyFrame* kf : map_->KeyFrames()) database_->Add(kf);  // a loaded map
  }
  if (options_.loop.enabled) {
    loop_closer_ = std::make_unique<LoopCloser>(options_.loop, map_.get(), database_.get(), camera_, bounds_,
                                                pyramid_, options_.matcher, tracking.pose,
                                                noise, depth_is_sensor);
  }
  if (options_.relocalisation) {
    relocalizer_ = std::make_unique<Relocalizer>(options_.relocaliser, database_.get(), camera_, bounds_,
                                                 pyramid_, options_.matcher, tracking.pose,
                                                 noise, depth_is_sensor);
    tracker_->SetRelocalizer([this](Frame& frame) { return relocalizer_->Relocalize(frame); });
  }
  if (options_.static_instances.enabled) {
    static_gate_.emplace(options_.static_instances, camera_, pyramid_);
  }
  mapper_->SetKeyFrameSink([this](KeyFrame* keyframe) { OnKeyFrameMapped(keyframe); });
  mapper_->SetKeyFrameCulledCallback([this](KeyFrame* keyframe) {
    if (database_) database_->Erase(keyframe);
  });
  if (options_.threaded) {
    mapper_->Start(options_.background_niceness);
    if (loop_closer_) loop_closer_->Start(options_.background_niceness);
  }
}

SlamSystem::~SlamSystem() { Finish(); }

void SlamSystem::OnKeyFrameMapped(KeyFrame* keyframe) {
  if (loop_closer_) {
    // The loop closer indexes the keyframe after querying with it.
    if (options_.threaded) {
      loop_closer_->Enqueue(keyframe);
    } else {
      loop_closer_->ProcessKeyFrame(keyframe);
    }
  } else if (database_) {
    database_->Add(keyframe);
  }
  if (consumer_) consumer_(keyframe);
}

TrackingResult SlamSystem::Track(const frontend::FeatureFrame& frame) {
  std::shared_ptr<const FeatureSet> features;
  std::vector<int> released;  // held keypoints of static instances, appended to the features
  if (frame.ok()) {
    if (static_gate_) released = static_gate_->Admit(frame.held);
    features = released.empty() ? FeatureSet::FromFeatureFrame(frame, camera_, pyramid_.num_levels,
                                                               options_.grid_cell_px)
                                : FeatureSet::FromFeatureFrame(
                                      StaticInstanceGate::WithReleased(frame, released), camera_,
                                      pyramid_.num_levels, options_.grid_cell_px);
  } else {
    spdlog::warn("frame {}: {}; counted as lost", frame.index, frame.error);
    features = std::make_shared<FeatureSet>();
  }
  TrackingResult result =
      tracker_->Track(features, frame.index, frame.timestamp, !options_.threaded || mapper_->Idle());
  if (static_gate_ && frame.ok()) UpdateStaticInstances(frame, released, &result);
  if (result.new_keyframe != nullptr && !options_.localization_only) {
    if (options_.threaded) {
      mapper_->Enqueue(result.new_keyframe);
    } else {
      mapper_->ProcessKeyFrame(result.new_keyframe);
    }
  }
  return result;
}

void SlamSystem::UpdateStaticInstances(const frontend::FeatureFrame& frame,
                                       const std::vector<int>& released, TrackingResult* result) {
  std::lock_guard lock(map_->mutex());
  // The released keypoints follow the frame's own in the tracked frame.
  const Frame& tracked = tracker_->last_frame();
  std::vector<MapPoint*> points(released.size(), nullptr);
  for (std::size_t r = 0; r < released.size(); ++r) {
    const std::size_t i = frame.size() + r;
    if (i < tracked.map_points.size()) points[r] = tracked.map_points[i];
  }
  const StaticInstanceVerdicts verdicts =
      static_gate_->Update(frame.held, result->T_world_cam, result->depth_scale, points,
                           options_.localization_only ? nullptr : map_.get());
  result->kept_instance_keypoints = released;
  result->culled_instance_points = verdicts.culled_points;
}

void SlamSystem::Finish() {
  if (finished_) return;
  finished_ = true;
  if (options_.localization_only) return;
  if (mapper_->threaded()) {
    mapper_->WaitUntilIdle();
    mapper_->Stop();
  }
  if (loop_closer_) {
    loop_closer_->WaitUntilIdle();
    loop_closer_->Stop();
  }
  std::lock_guard lock(map_->mutex());
  tracker_->RefinePendingFrames();
  AnchorScale();
}

void SlamSystem::AnchorScale() {
  if (depth_is_sensor_ || !options_.scale_anchor.enabled) return;
  // Raw predictions are the metric reference, times the user's calibration if one was given.
  const double reference = options_.tracking.depth_scale.ReferenceFactor();
  const MapScaleAnchor anchor(options_.scale_anchor);
  const std::optional<double> scale = anchor.Estimate(*map_, reference);
  if (!scale) {
    spdlog::info("scale anchor: too few keyframes with predicted depth; map scale left as it is");
    return;
  }
  if (!anchor.Accepts(*scale)) {
    spdlog::info("scale anchor: factor {:.4f} outside [min_correction, max_correction]; map left", *scale);
    return;
  }
  MapScaleAnchor::Apply(*map_, *scale, pyramid_);
  tracker_->ScaleTrajectory(*scale);
  scale_correction_ = *scale;
  spdlog::info("scale anchor: map rescaled by {:.4f} to the network's median scale", *scale);
}

void SlamSystem::SaveMap(const std::filesystem::path& path) const {
  MapFileInfo info;
  info.camera = camera_;
  info.depth_is_sensor = depth_is_sensor_;
  info.depth_source = depth_is_sensor_ ? "sensor" : "predicted";
  info.pyramid_scale_factor = options_.pyramid_scale_factor;
  info.pyramid_levels = options_.pyramid_levels;
  info.grid_cell_px = options_.grid_cell_px;
  info.covisibility_min_shared = options_.mapping.covisibility_min_shared;
  slam::SaveMap(*map_, info, path);
  spdlog::info("map saved to {}", path.string());
}

int SlamSystem::MainComponent() const {
  std::map<int, std::size_t> frames;
  for (const auto& record : tracker_->records()) {
    if (record.reference != nullptr && record.state != TrackingState::kLost) {
      frames[record.reference->ResolvedComponent()]++;
    }
  }
  int best = 0;
  std::size_t best_count = 0;
  for (const auto& [component, count] : frames) {
    if (count > best_count) {
      best = component;
      best_count = count;
    }
  }
  return best;
}

std::size_t SlamSystem::FramesOutsideMainMap() const {
  std::lock_guard lock(map_->mutex());
  const int main = MainComponent();
  std::size_t outside = 0;
  for (const auto& record : tracker_->records()) {
    if (record.reference != nullptr && record.state != TrackingState::kLost &&
        record.reference->ResolvedComponent() != main) {
      ++outside;
    }
  }
  return outside;
}

io::Trajectory SlamSystem::CameraTrajectory() const {
  std::lock_guard lock(map_->mutex());
  const int main = MainComponent();
  io::Trajectory trajectory;
  for (const auto& record : tracker_->records()) {
    if (record.reference == nullptr || record.state == TrackingState::kLost) continue;
    if (record.reference->ResolvedComponent() != main) continue;
    const Rigid3d T_cam_world = record.T_cam_ref * record.reference->ResolvedT_cam_world();
    trajectory.push_back({record.timestamp, T_cam_world.Inverse()});
  }
  return trajectory;
}

io::Trajectory SlamSystem::KeyFrameTrajectory() const {
  std::lock_guard lock(map_->mutex());
  io::Trajectory trajectory;
  const int main = MainComponent();
  for (KeyFrame* kf : map_->KeyFrames()) {
    if (!kf->IsBad() && kf->component() == main) trajectory.push_back({kf->timestamp(), kf->T_world_cam()});
  }
  return trajectory;
}

std::vector<MapPointExport> SlamSystem::MapPoints() const {
  std::lock_guard lock(map_->mutex());
  std::vector<MapPointExport> out;
  for (MapPoint* mp : map_->MapPoints()) out.push_back({mp->position(), mp->color(), mp->NumObservations()});
  return out;
}

std::size_t SlamSystem::NumKeyFrames() const {
  std::lock_guard lock(map_->mutex());
  return map_->NumKeyFrames();
}

std::size_t SlamSystem::NumMapPoints() const {
  std::lock_guard lock(map_->mutex());
  return map_->NumMapPoints();
}

}  // namespace dropd::slam
