#include "dropd/slam/tracker.h"

#include <algorithm>
#include <mutex>
#include <spdlog/spdlog.h>

#include "dropd/core/errors.h"
#include "dropd/core/stopwatch.h"

namespace dropd::slam {

std::string TrackingStateName(TrackingState state) {
  switch (state) {
    case TrackingState::kNotInitialized:
      return "not_initialized";
    case TrackingState::kOk:
      return "ok";
    case TrackingState::kWeak:
      return "weak";
    case TrackingState::kLost:
      return "lost";
  }
  return "lost";
}

void TrackerOptions::Check() const {
  if (min_init_points < 3) throw ConfigError("slam.tracking.min_init_points", "must be >= 3");
  if (!(motion_radius_factor > 0.0)) throw ConfigError("slam.tracking.motion_radius_factor", "must be positive");
  if (!(local_map_radius_factor > 0.0)) throw ConfigError("slam.tracking.local_map_radius_factor", "must be positive");
  if (min_inliers_weak < 3) throw ConfigError("slam.tracking.min_inliers_weak", "must be >= 3");
  if (min_inliers_ok < min_inliers_weak) throw ConfigError("slam.tracking.min_inliers_ok", "must be >= min_inliers_weak");
  if (max_local_keyframes < 1) throw ConfigError("slam.tracking.max_local_keyframes", "must be >= 1");
  if (max_frames_between_keyframes < 1) throw ConfigError("slam.tracking.max_frames_between_keyframes", "must be >= 1");
  if (!(keyframe_tracked_ratio > 0.0 && keyframe_tracked_ratio <= 1.0)) throw ConfigError("slam.tracking.keyframe_tracked_ratio", "must be in (0, 1]");
  if (!(keyframe_tracked_ratio_predicted > 0.0 && keyframe_tracked_ratio_predicted <= 1.0)) {
    throw ConfigError("slam.tracking.keyframe_tracked_ratio_predicted", "must be in (0, 1]");
  }
  if (!(keyframe_baseline_ratio_predicted >= 0.0))
    throw ConfigError("slam.tracking.keyframe_baseline_ratio_predicted", "must be >= 0");
  if (!(close_depth > 0.0)) throw ConfigError("slam.tracking.close_depth", "must be positive");
  if (new_points_min < 0) throw ConfigError("slam.tracking.new_points_min", "must be >= 0");
  pose.Check();
  depth_scale.Check();
  depth_reliability.Check();
  motion_check.Check();
  frame_refinement.Check();
}

Tracker::Tracker(const TrackerOptions& options, Map* map, const PinholeCamera& camera,
                 const ImageBounds& bounds, const ScalePyramid& pyramid,
                 const MatcherOptions& matcher_options, const DepthNoiseModel& depth_noise,
                 bool depth_is_sensor)
    : options_(options),
      map_(map),
      camera_(camera),
      pyramid_(pyramid),
      depth_noise_(depth_noise),
      depth_is_sensor_(depth_is_sensor),
      projection_matcher_(matcher_options, camera, bounds, pyramid),
      descriptor_matcher_(matcher_options, pyramid),
      pose_optimizer_(options.pose, camera),
      depth_scale_(options.depth_scale),
      reliability_(options.depth_reliability, camera.width(), camera.height(),
                   depth_noise.options().predicted_relative),
      frame_refiner_(options.frame_refinement, &pose_optimizer_, depth_is_sensor) {
  if (options_.motion_check.enabled) motion_check_.emplace(options_.motion_check, camera, pyramid);
  if (options_.motion_check.enabled && options_.motion_check.init.frames > 0) {
    motion_init_.emplace(options_.motion_check.init, options_.motion_check.InitThresholds(), camera,
                         matcher_options);
  }
  std::lock_guard lock(map_->mutex());
  if (map_->NumKeyFrames() > 0) {
    // A loaded map: the first frames have to be relocalised in it.
    state_ = TrackingState::kLost;
    component_ = map_->NumComponents() - 1;
  }
}

TrackingResult Tracker::Track(std::shared_ptr<const FeatureSet> features, std::size_t frame_index,
                              Timestamp timestamp, bool mapper_idle) {
  Stopwatch timer;
  std::lock_guard lock(map_->mutex());
  if (map_->big_change_index() != seen_map_change_) ResyncWithMap();
  Frame frame(frame_index, timestamp, std::move(features));
  ApplyDepthScale(frame, depth_scale_.Prediction());
  AssignDepthSigmas(frame);
  TrackingResult result;
  last_check_ = MotionCheckResult{};
  result.frame_index = frame_index;
  result.timestamp = timestamp;

  if (state_ == TrackingState::kNotInitialized) {
    if (motion_init_ ? InitializeOnDominantMotion(frame, &result) : Initialize(frame)) {
      result.method = "init";
      result.new_keyframe = last_keyframe_;
      state_ = TrackingState::kOk;
    }
  } else {
    bool ok = false;
    if (velocity_ && last_frame_.has_pose) {
      ok = TrackMotionModel(frame);
      if (ok) result.method = "motion_model";
    }
    if (!ok && reference_keyframe_ != nullptr) {
      ok = TrackReferenceKeyFrame(frame);
      if (ok) result.method = "reference_keyframe";
    }
    if (!ok && relocalizer_) {
      ok = relocalizer_(frame);
      if (ok) result.method = "relocalisation";
    }
    int inliers = ok ? TrackLocalMap(frame) : 0;
    if (inliers >= options_.min_inliers_weak) UpdateDepth(frame);
    if (inliers >= options_.min_inliers_ok) {
      state_ = TrackingState::kOk;
    } else if (inliers >= options_.min_inliers_weak) {
      state_ = TrackingState::kWeak;
    } else {
      state_ = TrackingState::kLost;
    }
    result.inliers = inliers;
    // Only frames that could have been relocalised count towards giving up on the map: a second
    // of blank or blurred frames must not start a new map before the first good frame is tried.
    if (state_ != TrackingState::kLost) {
      consecutive_lost_ = 0;
    } else if (static_cast<int>(frame.size()) >= options_.min_init_points) {
      ++consecutive_lost_;
    }
    if (state_ != TrackingState::kLost) {
      velocity_ = last_frame_.has_pose
                      ? std::optional<Rigid3d>(frame.T_cam_world * last_frame_.T_cam_world.Inverse())
                      : std::nullopt;
      if (!options_.localization_only && NeedNewKeyFrame(frame, inliers, mapper_idle)) {
        // A keyframe's new points come from depth: without it the next frame with depth is
        // taken instead, and the front end is asked for that.
        if (frame.features->depth_skipped) {
          result.wants_depth = true;
        } else {
          result.new_keyframe = CreateKeyFrame(frame);
        }
      }
    } else {
      velocity_.reset();
      frame.has_pose = false;
      if (!options_.localization_only && options_.new_map_after_lost_frames > 0 &&
          consecutive_lost_ >= options_.new_map_after_lost_frames) {
        // Give up on the current map for now: the next frame with depth starts a new one.
        component_ = map_->NewComponent();
        state_ = TrackingState::kNotInitialized;
        reference_keyframe_ = nullptr;
        consecutive_lost_ = 0;
        spdlog::warn("frame {}: lost for {} frames, starting map {}", frame.id,
                     options_.new_map_after_lost_frames, component_);
      }
    }
  }
  result.state = state_;
  // Weak, lost or not started: recovery and a new map go better with depth.
  if (state_ != TrackingState::kOk) result.wants_depth = true;
  result.matches = frame.NumMatches();
  result.depth_scale = depth_scale_.Prediction();
  result.depth_sigma_factor = reliability_.FrameFactor();
  result.dropped_geometry = last_check_.flagged;
  result.culled_dynamic_points = last_check_.culled_points;
  if (last_check_.flagged > 0) result.dropped_by_geometry = frame.dynamic;
  if (frame.has_pose) {
    result.T_world_cam = frame.T_cam_world.Inverse();
    last_known_T_cam_world_ = frame.T_cam_world;
  }
  Record(frame, state_);
  KeepForRefinement(frame, result.new_keyframe != nullptr);
  last_frame_ = std::move(frame);
  result.tracking_ms = timer.ElapsedMs();
  return result;
}

bool Tracker::Initialize(Frame& frame) {
  int with_depth = 0;
  for (double d : frame.depths) with_depth += d > 0.0;
  if (with_depth < options_.min_init_points) {
    spdlog::debug("frame {}: {} keypoints with depth, need {} to initialise", frame.id, with_depth,
                  options_.min_init_points);
    return false;
  }
  // A first map starts at the origin; a later one where the camera was last known to be.
  frame.T_cam_world = last_known_T_cam_world_.value_or(Rigid3d());
  frame.has_pose = true;
  KeyFrame* kf = map_->CreateKeyFrame(frame.id, frame.timestamp, frame.features, frame.depths,
                                      frame.T_cam_world, component_);
  kf->SetDepthSigmas(frame.depth_sigmas);
  // A later map starts at the last known pose, so its points go to world coordinates through it.
  const Rigid3d T_world_cam = frame.T_cam_world.Inverse();
  for (int i = 0; i < static_cast<int>(frame.size()); ++i) {
    if (frame.depths[i] > 0.0) AddPointFromDepth(frame, kf, i, i, T_world_cam);
  }
  AdoptKeyFrame(frame, kf);
  local_keyframes_ = {kf};
  StartTravel(frame);
  spdlog::info("map {} initialised at frame {} with {} points", component_, frame.id,
               map_->NumMapPoints());
  return true;
}

bool Tracker::TrackMotionModel(Frame& frame) {
  frame.T_cam_world = *velocity_ * last_frame_.T_cam_world;
  frame.ClearMatches();
  int matches = projection_matcher_.MatchFromLastFrame(frame, last_frame_, options_.motion_radius_factor);
  if (matches < options_.min_motion_matches) {
    frame.ClearMatches();
    matches = projection_matcher_.MatchFromLastFrame(frame, last_frame_, 2.0 * options_.motion_radius_factor);
  }
  if (matches < options_.min_motion_matches) return false;
  if (motion_check_) motion_check_->Prefilter(&frame);
  return OptimizePose(frame) >= options_.min_motion_inliers;
}

bool Tracker::TrackReferenceKeyFrame(Frame& frame) {
  frame.ClearMatches();
  const int matches = descriptor_matcher_.MatchKeyFrameToFrame(*reference_keyframe_, frame);
  if (matches < options_.min_reference_matches) return false;
  frame.T_cam_world = last_frame_.has_pose ? last_frame_.T_cam_world : reference_keyframe_->T_cam_world();
  if (motion_check_) motion_check_->Prefilter(&frame);
  return OptimizePose(frame) >= options_.min_reference_inliers;
}

PoseObservation Tracker::MatchObservation(const Frame& frame, int i) const {
  PoseObservation obs;
  obs.point_world = frame.map_points[i]->position();
  obs.pixel = frame.features->keypoints[i];
  obs.inv_sigma2_px = pyramid_.inv_sigma2[frame.features->levels[i]];
  if (options_.pose_depth_residuals && depth_noise_.HasPrior(frame.depths[i])) {
    obs.depth = frame.depths[i];
    obs.inv_sigma_depth = 1.0 / DepthSigma(frame, i);
  }
  return obs;
}

int Tracker::OptimizePose(Frame& frame) {
  std::vector<PoseObservation> observations;
  std::vector<int> indices;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    MapPoint* mp = frame.map_points[i];
    if (mp == nullptr) continue;
    PoseObservation obs = MatchObservation(frame, static_cast<int>(i));
    if (depth_noise_.options().point_uncertainty_in_tracking) {
      obs.inv_sigma2_px = 1.0 / (1.0 / obs.inv_sigma2_px + PointPixelVariance(*mp, frame));
    }
    observations.push_back(obs);
    indices.push_back(static_cast<int>(i));
  }
  if (observations.size() < 3) return 0;
  const auto result = pose_optimizer_.Optimize(frame.T_cam_world, observations);
  if (!result.T_cam_world.IsFinite()) return 0;
  frame.T_cam_world = result.T_cam_world;
  frame.has_pose = true;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (result.outliers[k]) frame.map_points[indices[k]] = nullptr;
    frame.outliers[indices[k]] = false;
  }
  return result.num_inliers;
}

int Tracker::TrackLocalMap(Frame& frame) {
  UpdateLocalKeyFrames(frame);
  UpdateLocalPoints(frame);
  MatchLocalPoints(frame);
  if (motion_check_ && !options_.localization_only) {
    // Robust pose first, then the movers' keypoints leave before the pose is refined.
    last_check_ = motion_check_->Apply(&frame, map_);
    if (last_check_.applied) frame.T_cam_world = *last_check_.T_cam_world;
  }
  const int inliers = OptimizePose(frame);
  if (!options_.localization_only) {
    for (MapPoint* mp : frame.map_points) {
      if (mp != nullptr) mp->IncreaseFound();
    }
  }
  return inliers;
}

void Tracker::UpdateLocalKeyFrames(Frame& frame) {
  std::unordered_map<KeyFrame*, int> counts;
  for (MapPoint* mp : frame.map_points) {
    if (mp == nullptr || mp->IsBad()) continue;
    for (const auto& [kf, idx] : mp->observations()) counts[kf]++;
  }
  local_keyframes_.clear();
  KeyFrame* best = nullptr;
  int best_count = 0;
  std::vector<std::pair<KeyFrame*, int>> sorted(counts.begin(), counts.end());
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second > b.second : a.first->id() < b.first->id();
  });
  std::unordered_map<KeyFrame*, bool> in_local;
  for (const auto& [kf, count] : sorted) {
    if (kf->IsBad()) continue;
    if (count > best_count) {
      best_count = count;
      best = kf;
    }
    local_keyframes_.push_back(kf);
    in_local[kf] = true;
  }
  const std::size_t direct = local_keyframes_.size();
  const auto try_add = [&](KeyFrame* kf) {
    if (kf == nullptr || kf->IsBad() || in_local.count(kf)) return;
    if (static_cast<int>(local_keyframes_.size()) >= options_.max_local_keyframes) return;
    local_keyframes_.push_back(kf);
    in_local[kf] = true;
  };
  for (std::size_t k = 0; k < direct; ++k) {
    KeyFrame* kf = local_keyframes_[k];
    for (KeyFrame* neighbor : kf->BestCovisibles(options_.local_keyframe_neighbors)) try_add(neighbor);
    for (KeyFrame* child : kf->children()) try_add(child);
    try_add(kf->parent());
  }
  if (best != nullptr) {
    reference_keyframe_ = best;
    frame.reference_keyframe = best;
  }
}

void Tracker::UpdateLocalPoints(const Frame& frame) {
  local_points_.clear();
  for (KeyFrame* kf : local_keyframes_) {
    for (MapPoint* mp : kf->map_points()) {
      if (mp == nullptr || mp->IsBad() || mp->last_frame_projected == frame.id) continue;
      mp->last_frame_projected = frame.id;
      local_points_.push_back(mp);
    }
  }
}

int Tracker::MatchLocalPoints(Frame& frame) {
  const int visible_increment = options_.localization_only ? 0 : 1;
  for (MapPoint* mp : frame.map_points) {
    if (mp == nullptr) continue;
    mp->IncreaseVisible(visible_increment);
    mp->last_frame_seen = frame.id;
  }
  const Vec3d center = frame.camera_center();
  std::vector<ProjectionCandidate> candidates;
  for (MapPoint* mp : local_points_) {
    if (mp->last_frame_seen == frame.id || mp->IsBad()) continue;
    auto c = projection_matcher_.Project(mp, frame.T_cam_world, center, options_.local_map_min_view_cos);
    if (!c) continue;
    mp->IncreaseVisible(visible_increment);
    candidates.push_back(*c);
  }
  return projection_matcher_.MatchCandidates(frame, candidates, options_.local_map_radius_factor);
}

void Tracker::ResyncWithMap() {
  seen_map_change_ = map_->big_change_index();
  if (records_.empty() || !last_frame_.has_pose) return;
  const TrajectoryRecord& last = records_.back();
  if (last.reference == nullptr) return;
  last_frame_.T_cam_world = last.T_cam_ref * last.reference->ResolvedT_cam_world();
}

void Tracker::Record(const Frame& frame, TrackingState state) {
  TrajectoryRecord record;
  record.timestamp = frame.timestamp;
  record.frame_index = frame.id;
  record.state = state;
  KeyFrame* ref = frame.reference_keyframe ? frame.reference_keyframe : reference_keyframe_;
  if (frame.has_pose && ref != nullptr) {
    record.reference = ref;
    record.T_cam_ref = frame.T_cam_world * ref->T_world_cam();
  }
  records_.push_back(record);
}

}  // namespace dropd::slam
