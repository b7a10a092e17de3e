// Tracker: frames handed to the frame refiner (frame_refiner.h), kept apart from tracker.cc's
// matching and keyframe logic. Each tracked frame's inlier matches are stored as they entered its
// last pose optimisation, and frames whose delay has passed are re-solved against the map (and
// once more against the final map when the run ends).

#include <spdlog/spdlog.h>

#include "dropd/slam/map_point.h"
#include "dropd/slam/tracker.h"

namespace dropd::slam {

void Tracker::KeepForRefinement(const Frame& frame, bool is_keyframe) {
  if (!options_.frame_refinement.enabled || options_.localization_only) return;
  const std::size_t keyframes = map_->NumKeyFramesCreated();
  if (frame.has_pose && records_.back().reference != nullptr) {
    std::vector<StoredMatch> matches;
    for (std::size_t i = 0; i < frame.size(); ++i) {
      MapPoint* mp = frame.map_points[i];
      if (mp == nullptr || frame.outliers[i]) continue;
      const PoseObservation obs = MatchObservation(frame, static_cast<int>(i));
      StoredMatch match;
      match.point = mp;
      match.x = static_cast<float>(obs.pixel.x());
      match.y = static_cast<float>(obs.pixel.y());
      match.inv_sigma2_px = static_cast<float>(obs.inv_sigma2_px);
      match.depth = static_cast<float>(obs.depth);
      match.inv_sigma_depth = static_cast<float>(obs.inv_sigma_depth);
      matches.push_back(match);
    }
    frame_refiner_.Add(records_.size() - 1, keyframes, std::move(matches), is_keyframe);
  }
  frame_refiner_.RefineDue(keyframes, &records_);
}

void Tracker::RefinePendingFrames() {
  frame_refiner_.RefineAll(&records_);
  spdlog::debug("frame refinement: {} poses re-solved, {} kept as tracked, {} re-solved again "
                "against the final map",
                frame_refiner_.refined(), frame_refiner_.rejected(),
                frame_refiner_.final_pass_refined());
}

void Tracker::ScaleTrajectory(double scale) {
  for (TrajectoryRecord& record : records_) {
    record.T_cam_ref = Rigid3d(record.T_cam_ref.rotation(), scale * record.T_cam_ref.translation());
  }
  const Rigid3d& T = last_frame_.T_cam_world;
  last_frame_.T_cam_world = Rigid3d(T.rotation(), scale * T.translation());
  if (velocity_) velocity_ = Rigid3d(velocity_->rotation(), scale * velocity_->translation());
}

}  // namespace dropd::slam
