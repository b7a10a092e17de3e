#pragma once

// Frame-to-map tracking. A new frame is matched against the last frame under the constant-velocity
// prediction, else against the reference keyframe by descriptors, else (when a relocaliser is
// installed) relocalised; the pose is then refined against the local map (keyframes covisible with
// the matched points). Each stage ends in robust motion-only optimisation with depth residuals.
// The tracker decides when a frame becomes a keyframe and creates its new map points from depth;
// the System hands that keyframe to local mapping.
//
// Track() takes Map::mutex() for its whole duration: per-frame work is a few milliseconds.

#include <functional>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "dropd/slam/depth_noise_model.h"
#include "dropd/slam/depth_reliability_estimator.h"
#include "dropd/slam/depth_scale_estimator.h"
#include "dropd/slam/descriptor_matcher.h"
#include "dropd/slam/frame.h"
#include "dropd/slam/frame_refiner.h"
#include "dropd/slam/map.h"
#include "dropd/slam/motion_consistency_check.h"
#include "dropd/slam/pose_optimizer.h"
#include "dropd/slam/projection_matcher.h"
#include "dropd/slam/tracker_options.h"
#include "dropd/slam/tracking_state.h"
#include "dropd/slam/trajectory_record.h"

namespace dropd::slam {

class Tracker {
 public:
  Tracker(const TrackerOptions& options, Map* map, const PinholeCamera& camera,
          const ImageBounds& bounds, const ScalePyramid& pyramid,
          const MatcherOptions& matcher_options, const DepthNoiseModel& depth_noise,
          bool depth_is_sensor);

  // `mapper_idle` tells whether local mapping could take a keyframe right now.
  TrackingResult Track(std::shared_ptr<const FeatureSet> features, std::size_t frame_index,
                       Timestamp timestamp, bool mapper_idle);

  // Optional recovery stage used when both tracking strategies fail (loop-closing module).
  using Relocalizer = std::function<bool(Frame& frame)>;
  void SetRelocalizer(Relocalizer relocalizer) { relocalizer_ = std::move(relocalizer); }

  TrackingState state() const { return state_; }
  const std::vector<TrajectoryRecord>& records() const { return records_; }
  const Frame& last_frame() const { return last_frame_; }
  // Re-solves the frames still waiting for refinement (frame_refiner.h); called once the map is
  // final. Requires the map lock.
  void RefinePendingFrames();
  // The world was rescaled about its origin (map_scale_anchor.h): frame poses relative to their
  // keyframes and the last frame follow. Requires the map lock.
  void ScaleTrajectory(double scale);
  const FrameRefiner& frame_refiner() const { return frame_refiner_; }

 private:
  bool Initialize(Frame& frame);
  // The first map once the motion check's initializer found the dominant motion over several
  // frames (tracker_motion_init.cc); fills in the waiting frames' trajectory records.
  bool InitializeOnDominantMotion(Frame& frame, TrackingResult* result);
  void FillInWaitingFrame(Frame& frame, const std::optional<Rigid3d>& T_cam_anchor,
                          const AnchorMatches& matches, const std::vector<int>& anchor_index,
                          const Frame& anchor);
  bool TrackMotionModel(Frame& frame);
  bool TrackReferenceKeyFrame(Frame& frame);
  int TrackLocalMap(Frame& frame);
  void UpdateLocalKeyFrames(Frame& frame);
  void UpdateLocalPoints(const Frame& frame);
  int MatchLocalPoints(Frame& frame);
  int OptimizePose(Frame& frame);
  // Match i of `frame` (map point set) as pose optimisation sees it: the keypoint with its level's
  // pixel variance and, when used, its depth with sigma_d. Tracking and the frame refiner share it.
  PoseObservation MatchObservation(const Frame& frame, int i) const;
  // Depth handling (tracker_depth.cc): scale correction, the per-keypoint sigma_d of the frame,
  // and the online reliability estimate that feeds it. UpdateDepth re-optimises the pose when
  // either changed.
  void UpdateDepth(Frame& frame);
  bool UpdateDepthScale(Frame& frame);
  // Depth scale mode auto: whether the camera has gone far enough from the first keyframe for
  // the map's scale to be followed (latched once true); StartTravel sets that origin.
  bool FollowsMapScale(const Frame& frame);
  void StartTravel(const Frame& frame);
  // Depth scale mode auto: whether the network's prior width alone says to follow the map.
  bool FollowsFromStart() const;
  bool UpdateDepthReliability(const Frame& frame);
  void ApplyDepthScale(Frame& frame, double factor) const;
  void AssignDepthSigmas(Frame& frame) const;
  double DepthSigma(const Frame& frame, int i) const;
  // Pixel variance that a map point's own depth uncertainty adds to a match in `frame`.
  double PointPixelVariance(const MapPoint& mp, const Frame& frame) const;
  bool NeedNewKeyFrame(const Frame& frame, int inliers, bool mapper_idle) const;
  // Predicted depth: the camera moved far enough from the last keyframe for the views to
  // triangulate (keyframe_baseline_ratio_predicted).
  bool WideBaseline(const Frame& frame) const;
  KeyFrame* CreateKeyFrame(Frame& frame);
  // A map point at keypoint i's depth, observed by `kf` as its keypoint `kf_index`.
  void AddPointFromDepth(Frame& frame, KeyFrame* kf, int i, int kf_index,
                         const Rigid3d& T_world_cam);
  // `kf` becomes the reference and last keyframe of `frame` and of the tracker.
  void AdoptKeyFrame(Frame& frame, KeyFrame* kf);
  // The keyframe's features: the frame's, less the keypoints the motion check flagged; `index`
  // maps frame keypoints to keyframe keypoints (-1 = dropped).
  std::shared_ptr<const FeatureSet> KeyFrameFeatures(const Frame& frame,
                                                     std::vector<int>* index) const;
  void Record(const Frame& frame, TrackingState state);
  // Hands a tracked frame's inlier matches to the refiner and re-solves the frames that are due.
  void KeepForRefinement(const Frame& frame, bool is_keyframe);
  // After loop closure / global BA moved the map, re-express the last frame in the new map frame.
  void ResyncWithMap();

  TrackerOptions options_;
  Map* map_;
  PinholeCamera camera_;
  ScalePyramid pyramid_;
  DepthNoiseModel depth_noise_;
  bool depth_is_sensor_;
  ProjectionMatcher projection_matcher_;
  DescriptorMatcher descriptor_matcher_;
  PoseOptimizer pose_optimizer_;
  DepthScaleEstimator depth_scale_;
  DepthReliabilityEstimator reliability_;
  Relocalizer relocalizer_;
  std::optional<MotionConsistencyCheck> motion_check_;  // slam.motion_check.enabled
  MotionCheckResult last_check_;                        // of the frame being tracked
  std::optional<DominantMotionInitializer> motion_init_;  // slam.motion_check.init.frames > 0
  FrameRefiner frame_refiner_;

  TrackingState state_ = TrackingState::kNotInitialized;
  Frame last_frame_;
  std::optional<Rigid3d> velocity_;  // T_cur_last: last camera -> current camera
  KeyFrame* reference_keyframe_ = nullptr;
  KeyFrame* last_keyframe_ = nullptr;
  std::optional<Vec3d> travel_origin_;  // first keyframe's camera centre (auto depth scale)
  double travel_origin_depth_ = 0.0;    // and its median depth
  bool following_map_scale_ = false;
  std::size_t last_keyframe_frame_ = 0;
  std::vector<KeyFrame*> local_keyframes_;
  std::vector<MapPoint*> local_points_;
  std::vector<TrajectoryRecord> records_;
  int seen_map_change_ = 0;
  int consecutive_lost_ = 0;
  int component_ = 0;                              // map component new keyframes join
  std::optional<Rigid3d> last_known_T_cam_world_;  // where a new map starts
};

}  // namespace dropd::slam
