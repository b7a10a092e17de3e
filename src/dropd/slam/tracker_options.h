#pragma once

// Options of the tracking thread: initialisation, the three tracking strategies, the tracking
// quality thresholds and the keyframe policy (RGB-D flavour of ORB-SLAM's rules).

#include "dropd/slam/depth_reliability_estimator.h"
#include "dropd/slam/depth_scale_estimator.h"
#include "dropd/slam/frame_refiner.h"
#include "dropd/slam/motion_consistency_check.h"
#include "dropd/slam/pose_optimizer.h"

namespace dropd::slam {

struct TrackerOptions {
  int min_init_points = 50;             // keypoints with valid depth to start a map
  // Use each keypoint's measured depth as a residual in motion-only optimisation (as RGB-D
  // ORB-SLAM does with its virtual stereo coordinate); otherwise depth only creates map points.
  bool pose_depth_residuals = true;
  double motion_radius_factor = 2.0;    // x matcher.projection_radius_px for last-frame search
  int min_motion_matches = 20;          // retry with a doubled radius below this
  int min_motion_inliers = 10;          // below: fall back to reference-keyframe tracking
  int min_reference_matches = 15;
  int min_reference_inliers = 10;
  double local_map_radius_factor = 3.0;  // x matcher.local_map_radius_px (RGB-D value)
  int max_local_keyframes = 80;
  int local_keyframe_neighbors = 10;
  double local_map_min_view_cos = 0.5;  // reject views more than 60 deg off the mean direction
  int min_inliers_ok = 30;              // local-map inliers for state OK
  int min_inliers_weak = 15;            // ... for state WEAK; fewer = LOST
  // Keyframe policy.
  int max_frames_between_keyframes = 30;  // = camera fps: at least one keyframe per second
  int min_frames_between_keyframes = 0;
  double keyframe_tracked_ratio = 0.75;   // insert when tracking fewer than this share of ref points
  // The same with predicted depth. Without a sensor the system is monocular at heart, and more
  // keyframes give more multi-view evidence (ORB-SLAM: 0.9 monocular, 0.75 RGB-D): at 0.85 the
  // photo suite's corridor went 7.8 -> 3.5 mm sim3 and desk 1.3 -> 0.7, but walking_people got
  // worse (2.5 -> 3.7) and loop_room's back end 10x slower (docs/results.md), so the default
  // stays the RGB-D value until that is understood.
  double keyframe_tracked_ratio_predicted = 0.75;
  // Predicted depth: a frame is also informative once its camera centre is this far (as a share
  // of the last keyframe's median scene depth) from the last keyframe's. Parallax is what lets
  // the views correct the network's depth, and a camera gliding along a wall keeps tracking most
  // of its reference keyframe's points long after the views could have triangulated them; a camera
  // hovering in place (where more keyframes only add correlated network priors) is unaffected.
  // 0 = off (as with sensor depth, which needs no parallax).
  double keyframe_baseline_ratio_predicted = 0.05;
  double close_depth = 3.0;               // m; "close" points are well constrained by depth
  // Predicted depth: count close points by the network's depth (times the global factor), not by
  // the map-consistent rescaled one. On a hovering camera the map and the factor shrink together
  // (photo_rotation: factor 1 -> 0.62-0.78), ever more points fall below close_depth, the close
  // test stops asking for keyframes and the map thins out (52 -> 14 keyframes, sim3 3.4 -> 3.9
  // mm; seed 4: 58 -> 17, 4.3 -> 7.6). By the network's depth the policy is the same for every
  // depth-scale mode (3.4, 3.9 mm). No effect with sensor depth or raw / global scale.
  bool close_depth_on_raw = true;
  int close_tracked_min = 100;            // insert if fewer close points tracked ...
  int close_untracked_min = 70;           // ... and this many close points could be added
  int keyframe_min_inliers = 15;          // never insert on a weaker frame
  int new_points_min = 100;               // points created per keyframe: at least the N nearest
  double new_points_max_depth = 0.0;      // m; 0 = no limit beyond the N nearest + all close ones
  // Lost for this many consecutive frames (relocalisation failing too): start a new map from the
  // next frame with enough depth, placed at the last known pose; loop closing merges it back when
  // it recognises the old map. 0 = never start a new map.
  int new_map_after_lost_frames = 30;
  // Track against the map without changing it (set by the system for --localization).
  bool localization_only = false;
  PoseOptimizerOptions pose;
  DepthScaleOptions depth_scale;
  DepthReliabilityOptions depth_reliability;
  MotionConsistencyOptions motion_check;  // off by default (docs/results.md has the measurements)
  FrameRefinementOptions frame_refinement;  // frames re-solved against the settled map

  void Check() const;
};

}  // namespace dropd::slam
