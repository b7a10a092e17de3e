#include "dropd/slam/frame_refiner.h"

#include <cmath>

#include "dropd/core/assert.h"
#include "dropd/core/errors.h"
#include "dropd/slam/keyframe.h"
#include "dropd/slam/map_point.h"

namespace dropd::slam {
namespace {

// A merged point lives on in the one that replaced it.
MapPoint* Resolve(MapPoint* point) {
  while (point != nullptr && point->replaced_by() != nullptr) point = point->replaced_by();
  return point != nullptr && !point->IsBad() ? point : nullptr;
}

}  // namespace

void FrameRefinementOptions::Check() const {
  if (max_pending_frames < 1) {
    throw ConfigError("slam.frame_refinement.max_pending_frames", "must be >= 1");
  }
  if (delay_keyframes < 0)
    throw ConfigError("slam.frame_refinement.delay_keyframes", "must be >= 0");
  if (!(min_inlier_ratio >= 0.0 && min_inlier_ratio <= 1.0)) {
    throw ConfigError("slam.frame_refinement.min_inlier_ratio", "must be in [0, 1]");
  }
  if (!(max_shift_m > 0.0))
    throw ConfigError("slam.frame_refinement.max_shift_m", "must be positive");
  if (min_point_observations < 0)
    throw ConfigError("slam.frame_refinement.min_point_observations", "must be >= 0");
  if (min_mature_matches < 3)
    throw ConfigError("slam.frame_refinement.min_mature_matches", "must be >= 3");
  if (final_pass_frames < 0)
    throw ConfigError("slam.frame_refinement.final_pass_frames", "must be >= 0");
}

FrameRefiner::FrameRefiner(const FrameRefinementOptions& options, const PoseOptimizer* optimizer,
                           bool depth_is_sensor)
    : options_(options), depth_is_sensor_(depth_is_sensor), optimizer_(optimizer) {
  DROPD_ASSERT(optimizer_ != nullptr, "FrameRefiner needs a pose optimizer");
}

void FrameRefiner::Add(std::size_t record_index, std::size_t keyframes_created,
                       std::vector<StoredMatch> matches, bool is_keyframe) {
  if (!options_.enabled) return;
  pending_.push_back({record_index, keyframes_created, std::move(matches), is_keyframe});
  ++added_;
}

int FrameRefiner::RefineDue(std::size_t keyframes_created, std::vector<TrajectoryRecord>* records) {
  int replaced = 0;
  const auto delay = static_cast<std::size_t>(options_.delay_keyframes);
  const auto max_pending = static_cast<std::size_t>(options_.max_pending_frames);
  const auto due = [&](const Pending& p) {
    return keyframes_created >= p.keyframes_created + delay || pending_.size() > max_pending;
  };
  const auto keep = static_cast<std::size_t>(options_.final_pass_frames);
  while (!pending_.empty() && delay > 0 && due(pending_.front())) {
    replaced += RefineCounted(pending_.front(), &records->at(pending_.front().record_index));
    if (keep > 0) settled_.push_back(std::move(pending_.front()));
    pending_.pop_front();
    if (settled_.size() > keep) settled_.pop_front();
  }
  return replaced;
}

int FrameRefiner::RefineAll(std::vector<TrajectoryRecord>* records) {
  int replaced = 0;
  for (const Pending& settled : settled_) {
    const bool refined = Refine(settled, &records->at(settled.record_index)) == Outcome::kRefined;
    final_refined_ += refined;
    replaced += refined;
  }
  settled_.clear();
  for (const Pending& pending : pending_)
    replaced += RefineCounted(pending, &records->at(pending.record_index));
  pending_.clear();
  return replaced;
}

bool FrameRefiner::RefineCounted(const Pending& pending, TrajectoryRecord* record) {
  const Outcome outcome = Refine(pending, record);
  refined_ += outcome == Outcome::kRefined;
  rejected_ += outcome == Outcome::kRejected;
  return outcome == Outcome::kRefined;
}

std::vector<PoseObservation> FrameRefiner::Observations(const Pending& pending,
                                                        std::size_t* resolved) const {
  std::vector<PoseObservation> all;
  std::vector<PoseObservation> mature;
  all.reserve(pending.matches.size());
  const int min_observations = depth_is_sensor_ ? 0 : options_.min_point_observations;
  for (const StoredMatch& match : pending.matches) {
    const MapPoint* point = Resolve(match.point);
    if (point == nullptr) continue;
    PoseObservation obs;
    obs.point_world = point->position();
    obs.pixel = Vec2d(match.x, match.y);
    obs.inv_sigma2_px = match.inv_sigma2_px;
    if (options_.use_depth && match.depth > 0.0f) {
      obs.depth = match.depth;
      obs.inv_sigma_depth = match.inv_sigma_depth;
    }
    all.push_back(obs);
    if (point->NumObservations() >= min_observations) mature.push_back(obs);
  }
  *resolved = all.size();
  const bool enough = static_cast<int>(mature.size()) >= options_.min_mature_matches;
  return enough ? mature : all;
}

FrameRefiner::Outcome FrameRefiner::Refine(const Pending& pending, TrajectoryRecord* record) const {
  if (pending.is_keyframe && record->reference != nullptr && !record->reference->IsBad()) {
    return Outcome::kSkipped;  // a live keyframe: bundle adjustment owns its pose
  }
  if (record->reference == nullptr || pending.matches.size() < 3) return Outcome::kSkipped;
  const Rigid3d T_cam_world_ref = record->reference->ResolvedT_cam_world();
  const Rigid3d initial = record->T_cam_ref * T_cam_world_ref;
  // Too many of the frame's points culled or merged away: the map around it changed too much.
  std::size_t resolved = 0;
  const std::vector<PoseObservation> observations = Observations(pending, &resolved);
  const double ratio = options_.min_inlier_ratio;
  if (static_cast<double>(resolved) < ratio * static_cast<double>(pending.matches.size())) {
    return Outcome::kRejected;
  }
  const PoseOptimizationResult result = optimizer_->Optimize(initial, observations);
  const double shift =
      (result.T_cam_world.Inverse().translation() - initial.Inverse().translation()).norm();
  const double needed = ratio * static_cast<double>(observations.size());
  if (!result.T_cam_world.IsFinite() || result.num_inliers < needed ||
      !(shift < options_.max_shift_m)) {
    return Outcome::kRejected;
  }
  record->T_cam_ref = result.T_cam_world * T_cam_world_ref.Inverse();
  return Outcome::kRefined;
}

}  // namespace dropd::slam
