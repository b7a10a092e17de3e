#include "dropd/slam/local_mapper.h"

#include <spdlog/spdlog.h>

#include <unordered_set>

#include "dropd/core/errors.h"
#include "dropd/core/stopwatch.h"
#include "dropd/core/thread_priority.h"
#include "dropd/slam/triangulation.h"

namespace dropd::slam {

void LocalMapperOptions::Check() const {
  if (covisibility_min_shared < 1) throw ConfigError("slam.mapping.covisibility_min_shared", "must be >= 1");
  if (triangulation_neighbors < 0) throw ConfigError("slam.mapping.triangulation_neighbors", "must be >= 0");
  if (!(min_parallax_cos > 0.0 && min_parallax_cos < 1.0)) throw ConfigError("slam.mapping.min_parallax_cos", "must be in (0, 1)");
  if (!(scale_consistency >= 1.0)) throw ConfigError("slam.mapping.scale_consistency", "must be >= 1");
  if (!(cull_min_found_ratio >= 0.0 && cull_min_found_ratio <= 1.0)) throw ConfigError("slam.mapping.cull_min_found_ratio", "must be in [0, 1]");
  if (!(redundant_ratio > 0.0 && redundant_ratio <= 1.0)) throw ConfigError("slam.mapping.redundant_ratio", "must be in (0, 1]");
  if (redundant_min_observers < 1) throw ConfigError("slam.mapping.redundant_min_observers", "must be >= 1");
  if (redundant_min_observers_predicted < 1) {
    throw ConfigError("slam.mapping.redundant_min_observers_predicted", "must be >= 1");
  }
  ba.Check();
}

LocalMapper::LocalMapper(const LocalMapperOptions& options, Map* map, const PinholeCamera& camera,
                         const ImageBounds& bounds, const ScalePyramid& pyramid,
                         const MatcherOptions& matcher_options, const DepthNoiseModel& depth_noise,
                         bool depth_is_sensor, std::size_t queue_capacity)
    : options_(options),
      map_(map),
      camera_(camera),
      pyramid_(pyramid),
      depth_noise_(depth_noise),
      depth_is_sensor_(depth_is_sensor),
      projection_matcher_(matcher_options, camera, bounds, pyramid),
      descriptor_matcher_(matcher_options, pyramid),
      bundle_adjuster_(options.ba, camera, pyramid, depth_noise, depth_is_sensor),
      queue_(queue_capacity) {}

LocalMapper::~LocalMapper() { Stop(); }

void LocalMapper::ProcessKeyFrame(KeyFrame* keyframe) {
  Stopwatch timer;
  {
    std::lock_guard lock(map_->mutex());
    AttachKeyFrame(keyframe);
    CullRecentPoints(keyframe);
  }
  if (options_.triangulation) {
    std::lock_guard lock(map_->mutex());
    TriangulateNewPoints(keyframe);
  }
  {
    std::lock_guard lock(map_->mutex());
    FuseNeighbours(keyframe);
  }
  double ba_ms = 0.0;
  if (options_.local_ba) {
    const auto ba = bundle_adjuster_.Run(*map_, keyframe, threaded() ? &abort_ba_ : nullptr);
    ba_ms = ba.solve_ms;
    spdlog::debug("local BA kf {}: {} free + {} fixed keyframes, {} points, {} observations, {} depth "
                  "priors, {} outliers removed, cost {:.1f} -> {:.1f}, {:.1f} ms{}",
                  keyframe->id(), ba.local_keyframes, ba.fixed_keyframes, ba.points, ba.observations,
                  ba.depth_priors, ba.removed_observations, ba.initial_cost, ba.final_cost,
                  ba.solve_ms, ba.aborted ? " (aborted)" : "");
  }
  if (options_.keyframe_culling) {
    std::lock_guard lock(map_->mutex());
    CullRedundantKeyFrames(keyframe);
  }
  {
    std::lock_guard lock(stats_mutex_);
    stats_.keyframe_ms.push_back(timer.ElapsedMs());
    stats_.ba_ms.push_back(ba_ms);
  }
  if (sink_) sink_(keyframe);
}

void LocalMapper::AttachKeyFrame(KeyFrame* keyframe) {
  for (std::size_t i = 0; i < keyframe->size(); ++i) {
    MapPoint* mp = keyframe->map_point(static_cast<int>(i));
    if (mp == nullptr) continue;
    if (mp->IsBad()) {
      keyframe->EraseMapPoint(static_cast<int>(i));
      continue;
    }
    if (!mp->IsObservedBy(keyframe)) {
      mp->AddObservation(keyframe, static_cast<int>(i));
      mp->UpdateNormalAndDepth(pyramid_);
      mp->ComputeDistinctiveDescriptor();
    } else {
      recent_points_.push_back(mp);  // created by the tracker together with this keyframe
    }
  }
  keyframe->UpdateConnections(options_.covisibility_min_shared);
}

void LocalMapper::CullRecentPoints(KeyFrame* keyframe) {
  int culled = 0;
  for (auto it = recent_points_.begin(); it != recent_points_.end();) {
    MapPoint* mp = *it;
    const std::size_t age = keyframe->id() - mp->first_keyframe_id();
    bool erase = false;
    if (mp->IsBad()) {
      erase = true;
    } else if (mp->FoundRatio() < options_.cull_min_found_ratio ||
               (age >= static_cast<std::size_t>(options_.cull_keyframe_span) &&
                mp->ObservationScore() <= options_.cull_min_observation_score)) {
      map_->CullMapPoint(mp);
      erase = true;
      ++culled;
    } else if (age > static_cast<std::size_t>(options_.cull_keyframe_span)) {
      erase = true;  // survived the probation period
    }
    it = erase ? recent_points_.erase(it) : std::next(it);
  }
  std::lock_guard lock(stats_mutex_);
  stats_.culled_points += culled;
}

void LocalMapper::TriangulateNewPoints(KeyFrame* keyframe) {
  int created = 0;
  for (KeyFrame* other : keyframe->BestCovisibles(options_.triangulation_neighbors)) {
    if (other->IsBad()) continue;
    const double baseline = (keyframe->camera_center() - other->camera_center()).norm();
    const double median_depth = other->SceneMedianDepth();
    if (!(median_depth > 0.0) || baseline / median_depth < options_.min_baseline_ratio) continue;
    for (const auto& [i1, i2] : descriptor_matcher_.MatchForTriangulation(*keyframe, *other, camera_)) {
      if (keyframe->map_point(i1) != nullptr || other->map_point(i2) != nullptr) continue;
      created += TriangulatePair(keyframe, other, i1, i2) ? 1 : 0;
    }
  }
  std::lock_guard lock(stats_mutex_);
  stats_.triangulated_points += created;
}

bool LocalMapper::TriangulatePair(KeyFrame* kf1, KeyFrame* kf2, int i1, int i2) {
  const FeatureSet& f1 = kf1->features();
  const FeatureSet& f2 = kf2->features();
  const Vec3d ray1 = kf1->T_world_cam().rotation() *
                     camera_.BackprojectUndistorted(f1.keypoints[i1], 1.0);
  const Vec3d ray2 = kf2->T_world_cam().rotation() *
                     camera_.BackprojectUndistorted(f2.keypoints[i2], 1.0);
  const double cos_parallax = ray1.dot(ray2) / (ray1.norm() * ray2.norm());
  const double d1 = kf1->depths()[i1];
  const double d2 = kf2->depths()[i2];
  std::optional<Vec3d> point;
  const bool from_parallax = cos_parallax > 0.0 && cos_parallax < options_.min_parallax_cos;
  // With the split depth loss the network is doubted: a point the views triangulate is not
  // rejected for disagreeing with it (that disagreement is what the point is there to correct).
  const bool check_depth = !(from_parallax && depth_noise_.split());
  if (from_parallax) {
    point = TriangulateTwoView(camera_, kf1->T_cam_world(), f1.keypoints[i1], kf2->T_cam_world(),
                               f2.keypoints[i2]);
  } else if (d1 > 0.0) {
    point = kf1->T_world_cam() * camera_.BackprojectUndistorted(f1.keypoints[i1], d1);
  } else if (d2 > 0.0) {
    point = kf2->T_world_cam() * camera_.BackprojectUndistorted(f2.keypoints[i2], d2);
  }
  if (!point) return false;
  // Valid in both views: in front, small reprojection error, agreeing with measured depth.
  for (const auto& [kf, idx, d] : {std::tuple{kf1, i1, d1}, std::tuple{kf2, i2, d2}}) {
    const Vec3d p = kf->T_cam_world() * *point;
    if (p.z() <= 0.0) return false;
    const int level = kf->features().levels[idx];
    const double err2 = (camera_.ProjectUndistorted(p) - kf->features().keypoints[idx]).squaredNorm();
    if (err2 * pyramid_.inv_sigma2[level] > options_.chi2_2d) return false;
    if (check_depth && d > 0.0 && std::abs(p.z() - d) > 2.0 * depth_noise_.Sigma(d, depth_is_sensor_)) {
      return false;
    }
  }
  const double dist1 = (*point - kf1->camera_center()).norm();
  const double dist2 = (*point - kf2->camera_center()).norm();
  if (dist1 <= 0.0 || dist2 <= 0.0) return false;
  const double ratio_dist = dist2 / dist1;
  const double ratio_scale = pyramid_.scale[f1.levels[i1]] / pyramid_.scale[f2.levels[i2]];
  if (ratio_dist * options_.scale_consistency < ratio_scale ||
      ratio_dist > ratio_scale * options_.scale_consistency) {
    return false;
  }
  MapPoint* mp = map_->CreateMapPoint(*point, kf1, f1.colors[i1]);
  mp->AddObservation(kf1, i1);
  mp->AddObservation(kf2, i2);
  kf1->AddMapPoint(i1, mp);
  kf2->AddMapPoint(i2, mp);
  mp->ComputeDistinctiveDescriptor();
  mp->UpdateNormalAndDepth(pyramid_);
  recent_points_.push_back(mp);
  return true;
}

void LocalMapper::FuseNeighbours(KeyFrame* keyframe) {
  std::vector<KeyFrame*> targets;
  std::unordered_set<KeyFrame*> seen{keyframe};
  for (KeyFrame* kf : keyframe->BestCovisibles(options_.fuse_neighbors)) {
    if (kf->IsBad() || !seen.insert(kf).second) continue;
    targets.push_back(kf);
  }
  const std::size_t first_level = targets.size();
  for (std::size_t t = 0; t < first_level; ++t) {
    for (KeyFrame* kf : targets[t]->BestCovisibles(options_.fuse_second_neighbors)) {
      if (kf->IsBad() || !seen.insert(kf).second) continue;
      targets.push_back(kf);
    }
  }
  int fused = 0;
  for (KeyFrame* target : targets) {
    fused += projection_matcher_.Fuse(target, keyframe->map_points(), options_.fuse_radius_px);
  }
  std::vector<MapPoint*> candidates;
  std::unordered_set<MapPoint*> added;
  for (KeyFrame* target : targets) {
    for (MapPoint* mp : target->map_points()) {
      if (mp == nullptr || mp->IsBad() || !added.insert(mp).second) continue;
      candidates.push_back(mp);
    }
  }
  fused += projection_matcher_.Fuse(keyframe, candidates, options_.fuse_radius_px);
  for (MapPoint* mp : keyframe->map_points()) {
    if (mp == nullptr || mp->IsBad()) continue;
    mp->ComputeDistinctiveDescriptor();
    mp->UpdateNormalAndDepth(pyramid_);
  }
  keyframe->UpdateConnections(options_.covisibility_min_shared);
  std::lock_guard lock(stats_mutex_);
  stats_.fused_points += fused;
}

void LocalMapper::CullRedundantKeyFrames(KeyFrame* keyframe) {
  int culled = 0;
  const int min_observers =
      depth_is_sensor_ ? options_.redundant_min_observers : options_.redundant_min_observers_predicted;
  // Copy: culling a neighbour edits this keyframe's covisibility list.
  const std::vector<KeyFrame*> covisibles = keyframe->OrderedCovisibles();
  for (KeyFrame* kf : covisibles) {
    if (kf->is_origin() || kf->IsBad() || kf == keyframe) continue;
    int points = 0;
    int redundant = 0;
    for (std::size_t i = 0; i < kf->size(); ++i) {
      MapPoint* mp = kf->map_point(static_cast<int>(i));
      if (mp == nullptr || mp->IsBad()) continue;
      const double d = kf->depths()[i];
      if (options_.redundant_max_depth > 0.0 && (d <= 0.0 || d > options_.redundant_max_depth)) continue;
      ++points;
      const int level = kf->features().levels[i];
      int observers = 0;
      for (const auto& [other, idx] : mp->observations()) {
        if (other == kf) continue;
        if (other->features().levels[idx] <= level + 1) ++observers;
        if (observers >= min_observers) break;
      }
      if (observers >= min_observers) ++redundant;
    }
    if (points > 0 && redundant > options_.redundant_ratio * points) {
      kf->SetBad();
      if (kf->IsBad()) {
        map_->EraseKeyFrame(kf);
        if (culled_callback_) culled_callback_(kf);
        ++culled;
      }
    }
  }
  std::lock_guard lock(stats_mutex_);
  stats_.culled_keyframes += culled;
}

void LocalMapper::Start(int niceness) {
  if (thread_.joinable()) return;
  thread_ = std::thread([this, niceness] {
    LowerCurrentThreadPriority(niceness);
    Run();
  });
}

void LocalMapper::Enqueue(KeyFrame* keyframe) {
  {
    std::lock_guard lock(pending_mutex_);
    ++pending_;
  }
  idle_ = false;
  abort_ba_ = true;
  if (!queue_.Push(keyframe)) {
    std::lock_guard lock(pending_mutex_);
    --pending_;
    pending_cv_.notify_all();
  }
}

void LocalMapper::Run() {
  while (auto keyframe = queue_.Pop()) {
    abort_ba_ = false;
    ProcessKeyFrame(*keyframe);
    std::lock_guard lock(pending_mutex_);
    --pending_;
    if (pending_ == 0) {
      idle_ = true;
      pending_cv_.notify_all();
    }
  }
}

void LocalMapper::WaitUntilIdle() {
  std::unique_lock lock(pending_mutex_);
  pending_cv_.wait(lock, [&] { return pending_ == 0; });
}

void LocalMapper::Stop() {
  queue_.Close();
  if (thread_.joinable()) thread_.join();
}

LocalMapperStats LocalMapper::Stats() const {
  std::lock_guard lock(stats_mutex_);
  return stats_;
}

}  // namespace dropd::slam
