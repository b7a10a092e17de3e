#pragma once

// Projection-guided matching: map points are projected with a predicted pose and compared only with
// keypoints near the projection, at the pyramid level their viewing distance predicts. This is the
// workhorse of tracking (last frame, local map) and of map maintenance (fusing duplicates).
// Callers must hold Map::mutex() because map points are read (and, for Fuse, modified).

#include <optional>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/rigid3d.h"
#include "dropd/slam/frame.h"
#include "dropd/slam/image_bounds.h"
#include "dropd/slam/matcher_options.h"
#include "dropd/slam/scale_pyramid.h"

namespace dropd::slam {

class KeyFrame;
class MapPoint;

struct ProjectionCandidate {
  MapPoint* point = nullptr;
  Vec2d pixel;               // undistorted projection
  double depth = 0.0;        // z in the camera
  int predicted_level = 0;
  double view_cos = 1.0;     // cosine between viewing ray and the point's mean normal
};

class ProjectionMatcher {
 public:
  ProjectionMatcher(const MatcherOptions& options, const PinholeCamera& camera,
                    const ImageBounds& bounds, const ScalePyramid& pyramid);

  // Frustum, distance-range and viewing-angle test; nullopt if the point cannot be seen.
  std::optional<ProjectionCandidate> Project(MapPoint* point, const Rigid3d& T_cam_world,
                                             const Vec3d& camera_center, double min_view_cos) const;

  // Matches the inlier map points of `last` into `current`, whose T_cam_world is the prediction.
  int MatchFromLastFrame(Frame& current, const Frame& last, double radius_factor) const;
  // Matches projected local-map candidates into keypoints of `current` that have no match yet.
  int MatchCandidates(Frame& current, const std::vector<ProjectionCandidate>& candidates,
                      double radius_factor) const;
  // Matches `points` into `current` given its pose, skipping those in `already_found`; for
  // relocalisation and loop verification. Returns the number of new matches.
  int MatchPointsWithPose(Frame& current, const std::vector<MapPoint*>& points,
                          double radius_factor, int max_distance) const;
  // Projects `points` into `keyframe`; each either becomes a new observation of the best keypoint or
  // is merged with the point that keypoint already has. Returns fused + added count.
  int Fuse(KeyFrame* keyframe, const std::vector<MapPoint*>& points, double radius_factor) const;

 private:
  // Best and second best descriptor distances among `indices` for `point`.
  void BestMatch(const Descriptor& descriptor, const std::vector<int>& indices,
                 const FeatureSet& features, int* best_index, int* best_distance,
                 int* best_level, int* second_distance, int* second_level) const;
  // Undoes matches (current index, reference angle) outside the dominant rotation; returns how
  // many were undone.
  int RejectByOrientation(Frame& current, const std::vector<std::pair<int, float>>& matches) const;

  MatcherOptions options_;
  PinholeCamera camera_;
  ImageBounds bounds_;
  ScalePyramid pyramid_;
};

}  // namespace dropd::slam
