#pragma once

// What the viewer shows of one moment of a run: the current frame with its keypoints and dynamic
// mask, the tracking state, and the map (points, keyframes, trajectory). The tracking thread fills
// it with plain copies and never touches it again; HTTP threads only read it (shared as const), so
// no lock guards its contents.

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

#include "dropd/core/rigid3d.h"
#include "dropd/core/types.h"

namespace dropd::viewer {

struct ViewerPoint {
  Eigen::Vector3f position;
  cv::Vec3b color;  // BGR, as the map keeps it
};

struct Snapshot {
  std::size_t frame_index = 0;
  Timestamp timestamp = 0.0;
  std::string state;          // TrackingStateName: "ok", "weak", "lost", ...
  std::string method;         // how the pose was found ("motion_model", ...)
  double tracking_fps = 0.0;  // frames tracked per second of wall time, smoothed
  int inliers = 0;
  bool finished = false;  // the run has ended; this is its final state

  cv::Mat image;                          // BGR or gray; may be empty
  cv::Mat dynamic_mask;                   // CV_8UC1, non-zero = dynamic; may be empty
  std::vector<cv::KeyPoint> keypoints;    // the static keypoints handed to tracking
  std::vector<bool> has_depth;            // per keypoint
  std::vector<bool> dropped_by_geometry;  // per keypoint, or empty

  std::optional<Rigid3d> T_world_cam;  // of the current frame, when tracked
  std::vector<ViewerPoint> map_points;
  AlignedVector<Rigid3d> keyframes;         // T_world_cam of each keyframe of the main map
  std::vector<Eigen::Vector3f> trajectory;  // camera centres of the tracked frames
  std::size_t total_map_points = 0;         // before any subsampling for the page
};

}  // namespace dropd::viewer
