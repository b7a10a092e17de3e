// Tracker: the first map on the dominant motion (dominant_motion_initializer.h), kept apart from
// tracker.cc. The frames that waited for the decision were reported as not initialised; once the
// map exists their trajectory records get the poses solved against it, so the trajectory still
// starts at the anchor frame.

#include <spdlog/spdlog.h>

#include "dropd/slam/keyframe.h"
#include "dropd/slam/tracker.h"

namespace dropd::slam {

bool Tracker::InitializeOnDominantMotion(Frame& frame, TrackingResult* result) {
  if (motion_init_->empty()) {
    // Only a frame that could start a map at once may become the anchor.
    int with_depth = 0;
    for (double d : frame.depths) with_depth += d > 0.0;
    if (with_depth < options_.min_init_points) return false;
  }
  std::optional<MotionInitResult> decision = motion_init_->Add(frame);
  if (!decision) return false;
  // The anchor without the keypoints left out: none of them becomes a map point.
  const Frame& waiting_anchor = decision->frames.front();
  std::vector<int> anchor_index;
  Frame anchor(waiting_anchor.id, waiting_anchor.timestamp,
               KeyFrameFeatures(waiting_anchor, &anchor_index));
  anchor.depths.clear();
  for (std::size_t i = 0; i < waiting_anchor.size(); ++i) {
    if (anchor_index[i] < 0) continue;
    anchor.depths.push_back(waiting_anchor.depths[i]);
    if (!waiting_anchor.depth_sigmas.empty()) {
      anchor.depth_sigmas.push_back(waiting_anchor.depth_sigmas[i]);
    }
  }
  if (!Initialize(anchor)) return false;
  // The first map's points were consistent over the baseline; the movers' region found in the
  // deciding frame stays out of the keyframe it may become and carries over to the next frame.
  const std::size_t last = decision->frames.size() - 1;
  std::vector<const MapPoint*> verified;
  for (const MapPoint* mp : anchor.map_points) {
    if (mp != nullptr) verified.push_back(mp);
  }
  if (decision->frames[last].dynamic.size() == frame.size()) {
    frame.dynamic = decision->frames[last].dynamic;
  }
  motion_check_->Seed(verified, frame);
  spdlog::info("frame {}: first map at frame {} on the dominant motion of {} frames, {} keypoints "
               "left out as moving",
               frame.id, anchor.id, decision->frames.size() - 1, decision->left_out);
  std::optional<Rigid3d> previous;
  for (std::size_t f = 0; f < last; ++f) {
    Frame& waiting = decision->frames[f];
    FillInWaitingFrame(waiting, decision->T_cam_anchor[f], decision->static_matches[f],
                       anchor_index, anchor);
    previous = waiting.has_pose ? std::optional<Rigid3d>(waiting.T_cam_world) : std::nullopt;
  }
  // The deciding frame is tracked against the new map as any other frame.
  frame.ClearMatches();
  frame.T_cam_world = decision->T_cam_anchor[last].value_or(Rigid3d()) * anchor.T_cam_world;
  for (const auto& [i, j] : decision->static_matches[last]) {
    if (anchor_index[i] >= 0) frame.map_points[j] = anchor.map_points[anchor_index[i]];
  }
  OptimizePose(frame);
  frame.has_pose = true;
  result->inliers = TrackLocalMap(frame);
  velocity_ = previous ? std::optional<Rigid3d>(frame.T_cam_world * previous->Inverse())
                       : std::nullopt;
  return true;
}

void Tracker::FillInWaitingFrame(Frame& waiting, const std::optional<Rigid3d>& T_cam_anchor,
                                 const AnchorMatches& matches,
                                 const std::vector<int>& anchor_index, const Frame& anchor) {
  waiting.has_pose = false;
  if (!T_cam_anchor) return;
  waiting.T_cam_world = *T_cam_anchor * anchor.T_cam_world;
  waiting.ClearMatches();
  for (const auto& [i, j] : matches) {
    if (anchor_index[i] >= 0) waiting.map_points[j] = anchor.map_points[anchor_index[i]];
  }
  if (waiting.id != anchor.id && OptimizePose(waiting) < options_.min_inliers_weak) return;
  waiting.has_pose = true;
  for (auto it = records_.rbegin(); it != records_.rend(); ++it) {
    if (it->frame_index != waiting.id) continue;
    if (it->reference != nullptr) return;  // already tracked: nothing to fill in
    it->reference = last_keyframe_;
    it->T_cam_ref = waiting.T_cam_world * last_keyframe_->T_world_cam();
    it->state = TrackingState::kOk;
    return;
  }
}

}  // namespace dropd::slam
