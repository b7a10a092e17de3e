#include "dropd/slam/loop_closer.h"

#include <spdlog/spdlog.h>

#include <unordered_set>

#include "dropd/core/errors.h"
#include "dropd/core/thread_priority.h"

namespace dropd::slam {

void LoopCloserOptions::Check() const {
  if (min_keyframes_in_map < 2) throw ConfigError("slam.loop.min_keyframes_in_map", "must be >= 2");
  if (min_keyframes_since_last_loop < 0) throw ConfigError("slam.loop.min_keyframes_since_last_loop", "must be >= 0");
  if (consistency_required < 0) throw ConfigError("slam.loop.consistency_required", "must be >= 0");
  if (max_candidates_verified < 1) throw ConfigError("slam.loop.max_candidates_verified", "must be >= 1");
  if (!(fuse_radius_px > 0.0)) throw ConfigError("slam.loop.fuse_radius_px", "must be positive");
  verify.Check();
  essential_graph.Check();
  global_bundle_adjustment.Check();
}

LoopCloser::LoopCloser(const LoopCloserOptions& options, Map* map, PlaceRecognizer* recognizer,
                       const PinholeCamera& camera, const ImageBounds& bounds,
                       const ScalePyramid& pyramid, const MatcherOptions& matcher_options,
                       const PoseOptimizerOptions& pose_options, const DepthNoiseModel& depth_noise,
                       bool depth_is_sensor)
    : options_(options),
      map_(map),
      recognizer_(recognizer),
      camera_(camera),
      bounds_(bounds),
      pyramid_(pyramid),
      matcher_options_(matcher_options),
      verifier_(options.verify, camera, bounds, pyramid, matcher_options, pose_options, depth_noise,
                depth_is_sensor),
      projection_matcher_(matcher_options, camera, bounds, pyramid),
      graph_optimizer_(options.essential_graph),
      global_ba_(options.global_bundle_adjustment, camera, pyramid, depth_noise, depth_is_sensor),
      queue_(64) {}

LoopCloser::~LoopCloser() { Stop(); }

void LoopCloser::ProcessKeyFrame(KeyFrame* keyframe) {
  std::vector<KeyFrame*> to_verify;
  {
    std::lock_guard lock(map_->mutex());
    if (keyframe->IsBad()) return;
    const bool eligible =
        options_.enabled && static_cast<int>(map_->NumKeyFrames()) >= options_.min_keyframes_in_map &&
        (!had_loop_ || keyframe->id() >= last_loop_keyframe_id_ +
                                             static_cast<std::size_t>(options_.min_keyframes_since_last_loop));
    if (eligible) {
      to_verify = ConsistentCandidates(recognizer_->LoopCandidates(keyframe));
    }
    recognizer_->Add(keyframe);
  }
  {
    std::lock_guard lock(stats_mutex_);
    ++stats_.queries;
  }
  for (std::size_t c = 0; c < to_verify.size() && c < static_cast<std::size_t>(options_.max_candidates_verified); ++c) {
    if (TryCloseLoop(keyframe, to_verify[c])) break;
  }
}

std::vector<KeyFrame*> LoopCloser::ConsistentCandidates(const std::vector<KeyFrame*>& candidates) {
  std::vector<ConsistentGroup> current_groups;
  std::vector<KeyFrame*> consistent;
  std::vector<bool> extended(consistent_groups_.size(), false);
  for (KeyFrame* candidate : candidates) {
    if (candidate->IsBad()) continue;
    ConsistentGroup group;
    group.keyframes.insert(candidate);
    for (KeyFrame* kf : candidate->OrderedCovisibles()) group.keyframes.insert(kf);
    bool matched_previous = false;
    bool accepted = false;
    for (std::size_t g = 0; g < consistent_groups_.size(); ++g) {
      const auto& previous = consistent_groups_[g].keyframes;
      const bool shares = std::any_of(group.keyframes.begin(), group.keyframes.end(),
                                      [&](KeyFrame* kf) { return previous.count(kf) > 0; });
      if (!shares) continue;
      matched_previous = true;
      const int consistency = consistent_groups_[g].consistency + 1;
      if (!extended[g]) {
        current_groups.push_back({group.keyframes, consistency});
        extended[g] = true;
      }
      if (consistency >= options_.consistency_required && !accepted) {
        consistent.push_back(candidate);
        accepted = true;
      }
    }
    if (!matched_previous) {
      group.consistency = 0;
      if (options_.consistency_required == 0) consistent.push_back(candidate);
      current_groups.push_back(std::move(group));
    }
  }
  consistent_groups_ = std::move(current_groups);
  return consistent;
}

std::optional<PlaceMatch> LoopCloser::Verify(KeyFrame* current, KeyFrame* candidate) {
  if (current->IsBad() || candidate->IsBad()) return std::nullopt;
  Frame query(current->frame_id(), current->timestamp(), current->feature_ptr());
  query.depths = current->depths();
  query.T_cam_world = current->T_cam_world();
  std::vector<MapPoint*> neighbourhood;
  std::unordered_set<MapPoint*> seen;
  std::vector<KeyFrame*> loop_group{candidate};
  for (KeyFrame* kf : candidate->OrderedCovisibles()) loop_group.push_back(kf);
  for (KeyFrame* kf : loop_group) {
    for (MapPoint* mp : kf->map_points()) {
      if (mp != nullptr && !mp->IsBad() && seen.insert(mp).second) neighbourhood.push_back(mp);
    }
  }
  return verifier_.Verify(query, candidate, neighbourhood);
}

std::optional<LoopClosureEvent> LoopCloser::TryCloseLoop(KeyFrame* current, KeyFrame* candidate) {
  LoopClosureEvent event;
  std::unordered_map<KeyFrame*, Rigid3d> non_corrected;
  std::map<KeyFrame*, std::set<KeyFrame*, KeyFrameIdLess>, KeyFrameIdLess> connections;
  {
    std::lock_guard lock(map_->mutex());
    // A covisible keyframe is already connected: that is no loop to close (and moving the
    // current neighbourhood would drag the candidate along).
    if (candidate == current || current->Weight(candidate) > 0) return std::nullopt;
    const auto match = Verify(current, candidate);
    {
      std::lock_guard stats_lock(stats_mutex_);
      ++stats_.candidates_verified;
      if (!match) ++stats_.candidates_rejected;
    }
    if (!match) return std::nullopt;
    correcting_ = true;
    Correct(current, candidate, *match, &event, &non_corrected, &connections);
    had_loop_ = true;
    last_loop_keyframe_id_ = current->id();
  }
  spdlog::info("loop closed: keyframe {} -> {} ({} inliers, correction {:.3f} m / {:.2f} deg)",
               event.current_keyframe, event.loop_keyframe, event.inliers,
               event.correction_translation, event.correction_rotation_deg);
  const auto graph = graph_optimizer_.Optimize(*map_, candidate, non_corrected, connections);
  event.essential_graph_ms = graph.solve_ms;
  correcting_ = false;
  if (options_.global_ba) {
    if (thread_.joinable()) {
      LaunchGlobalBa();
    } else {
      RunGlobalBa(&event);
    }
  }
  std::lock_guard stats_lock(stats_mutex_);
  stats_.loops.push_back(event);
  return event;
}

void LoopCloser::Correct(KeyFrame* current, KeyFrame* loop, const PlaceMatch& match,
                         LoopClosureEvent* event,
                         std::unordered_map<KeyFrame*, Rigid3d>* non_corrected,
                         std::map<KeyFrame*, std::set<KeyFrame*, KeyFrameIdLess>, KeyFrameIdLess>* connections) {
  // A loop inside one map moves the current neighbourhood; a loop into another map (one started
  // after tracking was lost) moves that whole map onto the old one and merges them.
  const bool merge = current->component() != loop->component();
  std::vector<KeyFrame*> group{current};
  if (merge) {
    for (KeyFrame* kf : map_->KeyFrames()) {
      if (kf != current && kf->component() == current->component()) group.push_back(kf);
    }
  } else {
    for (KeyFrame* kf : current->OrderedCovisibles()) group.push_back(kf);
  }
  const Rigid3d T_world_current = current->T_world_cam();
  std::unordered_map<KeyFrame*, std::set<KeyFrame*, KeyFrameIdLess>> previous_neighbours;
  std::unordered_set<MapPoint*> corrected_points;
  for (KeyFrame* kf : group) {
    const Rigid3d T_old = kf->T_cam_world();
    const Rigid3d T_new = (T_old * T_world_current) * match.T_cam_world;
    (*non_corrected)[kf] = T_old;
    for (MapPoint* mp : kf->map_points()) {
      if (mp == nullptr || mp->IsBad() || !corrected_points.insert(mp).second) continue;
      mp->SetPosition(T_new.Inverse() * (T_old * mp->position()));
    }
    kf->SetPose(T_new);
    if (merge) {
      kf->SetComponent(loop->component());
      kf->UnmarkOrigin();
    }
    const auto& covisibles = kf->OrderedCovisibles();
    previous_neighbours[kf] = {covisibles.begin(), covisibles.end()};
  }
  event->merged_maps = merge;
  event->current_keyframe = current->id();
  event->loop_keyframe = loop->id();
  event->inliers = match.inliers;
  const Rigid3d& T_old_current = (*non_corrected)[current];
  event->correction_translation = T_old_current.Inverse().DistanceTo(match.T_cam_world.Inverse());
  event->correction_rotation_deg = T_old_current.AngleTo(match.T_cam_world) * 180.0 / M_PI;

  // Fuse: the verified matches first, then everything the loop neighbourhood projects onto.
  std::vector<MapPoint*> loop_points;
  for (std::size_t i = 0; i < match.matches.size(); ++i) {
    MapPoint* loop_mp = match.matches[i];
    if (loop_mp == nullptr || loop_mp->IsBad()) continue;
    loop_points.push_back(loop_mp);
    MapPoint* existing = current->map_point(static_cast<int>(i));
    if (existing == loop_mp) continue;
    if (existing != nullptr && !existing->IsBad()) {
      existing->ReplaceWith(loop_mp);
    } else if (!loop_mp->IsObservedBy(current)) {
      loop_mp->AddObservation(current, static_cast<int>(i));
      current->AddMapPoint(static_cast<int>(i), loop_mp);
      loop_mp->ComputeDistinctiveDescriptor();
    }
  }
  std::unordered_set<MapPoint*> in_loop(loop_points.begin(), loop_points.end());
  for (KeyFrame* kf : loop->OrderedCovisibles()) {
    for (MapPoint* mp : kf->map_points()) {
      if (mp != nullptr && !mp->IsBad() && in_loop.insert(mp).second) loop_points.push_back(mp);
    }
  }
  for (KeyFrame* kf : group) projection_matcher_.Fuse(kf, loop_points, options_.fuse_radius_px);
  for (MapPoint* mp : corrected_points) {
    if (!mp->IsBad()) mp->UpdateNormalAndDepth(pyramid_);
  }
  const std::set<KeyFrame*, KeyFrameIdLess> group_set(group.begin(), group.end());
  for (KeyFrame* kf : group) {
    kf->UpdateConnections(options_.covisibility_min_shared);
    for (KeyFrame* other : kf->OrderedCovisibles()) {
      if (previous_neighbours[kf].count(other) == 0 && group_set.count(other) == 0) {
        (*connections)[kf].insert(other);
      }
    }
  }
  current->AddLoopEdge(loop);
  loop->AddLoopEdge(current);
  map_->InformBigChange();
}

void LoopCloser::RunGlobalBa(LoopClosureEvent* event) {
  gba_running_ = true;
  const auto stats = global_ba_.Run(*map_, &gba_abort_);
  gba_running_ = false;
  if (event != nullptr) event->global_ba_ms = stats.solve_ms;
  spdlog::info("global BA: {} keyframes, {} points, {:.0f} ms{}", stats.keyframes, stats.points,
               stats.solve_ms, stats.aborted ? " (aborted)" : "");
}

void LoopCloser::LaunchGlobalBa() {
  std::lock_guard lock(gba_mutex_);
  if (gba_thread_.joinable()) {
    gba_abort_ = true;  // a newer loop supersedes the running global BA
    gba_thread_.join();
  }
  gba_abort_ = false;
  gba_thread_ = std::thread([this] {
    LowerCurrentThreadPriority(niceness_);
    RunGlobalBa(nullptr);
  });
}

void LoopCloser::Start(int niceness) {
  if (thread_.joinable()) return;
  niceness_ = niceness;
  thread_ = std::thread([this] {
    LowerCurrentThreadPriority(niceness_);
    Run();
  });
}

void LoopCloser::Enqueue(KeyFrame* keyframe) {
  {
    std::lock_guard lock(pending_mutex_);
    ++pending_;
  }
  if (!queue_.Push(keyframe)) {
    std::lock_guard lock(pending_mutex_);
    --pending_;
    pending_cv_.notify_all();
  }
}

void LoopCloser::Run() {
  while (auto keyframe = queue_.Pop()) {
    ProcessKeyFrame(*keyframe);
    std::lock_guard lock(pending_mutex_);
    --pending_;
    pending_cv_.notify_all();
  }
}

void LoopCloser::WaitUntilIdle() {
  {
    std::unique_lock lock(pending_mutex_);
    pending_cv_.wait(lock, [&] { return pending_ == 0; });
  }
  std::lock_guard lock(gba_mutex_);
  if (gba_thread_.joinable()) gba_thread_.join();
}

void LoopCloser::Stop() {
  queue_.Close();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(gba_mutex_);
  if (gba_thread_.joinable()) gba_thread_.join();
}

LoopCloserStats LoopCloser::Stats() const {
  std::lock_guard lock(stats_mutex_);
  return stats_;
}

}  // namespace dropd::slam
