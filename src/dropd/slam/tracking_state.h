#pragma once

// What the tracker reports for each frame. kWeak means a pose was estimated but with few inliers;
// callers may trust it less (reports colour it differently), the map is still updated.

#include <optional>
#include <string>
#include <vector>

#include "dropd/core/rigid3d.h"

namespace dropd::slam {

enum class TrackingState { kNotInitialized, kOk, kWeak, kLost };

std::string TrackingStateName(TrackingState state);

class KeyFrame;

struct TrackingResult {
  std::size_t frame_index = 0;
  Timestamp timestamp = 0.0;
  TrackingState state = TrackingState::kNotInitialized;
  std::optional<Rigid3d> T_world_cam;
  int matches = 0;
  int inliers = 0;
  double depth_scale = 1.0;         // factor applied to this frame's depths
  double depth_sigma_factor = 1.0;  // online reliability: sigma_d / nominal, frame-wide
  std::string method;  // "init", "motion_model", "reference_keyframe", "relocalisation"
  KeyFrame* new_keyframe = nullptr;
  double tracking_ms = 0.0;
  // Motion consistency check (slam.motion_check): keypoints dropped by geometry, map points culled.
  int dropped_geometry = 0;
  int culled_dynamic_points = 0;
  std::vector<bool> dropped_by_geometry;  // per keypoint of the frame; empty when none was
  // Static-instance check (slam.static_instances): held keypoints of instances measured static
  // that tracking used (indices into FeatureFrame::held, ascending), and the map points culled
  // because a released instance started to move.
  std::vector<int> kept_instance_keypoints;
  int culled_instance_points = 0;
  // The back end wants depth on its next frame (frontend.depth_every > 1): a keyframe was due on
  // this frame, which had none, or tracking is not ok.
  bool wants_depth = false;

  bool tracked() const { return state == TrackingState::kOk || state == TrackingState::kWeak; }
  int kept_static_instance() const { return static_cast<int>(kept_instance_keypoints.size()); }
};

}  // namespace dropd::slam
