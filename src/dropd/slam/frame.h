#pragma once

// The frame being tracked: shared immutable features plus the tracker's working state (pose,
// keypoint -> map point matches, outlier flags, depths after scale correction).

#include <memory>
#include <vector>

#include "dropd/core/rigid3d.h"
#include "dropd/slam/feature_set.h"

namespace dropd::slam {

class KeyFrame;
class MapPoint;

struct Frame {
  Frame() = default;
  Frame(std::size_t id, Timestamp timestamp, std::shared_ptr<const FeatureSet> features);

  std::size_t id = 0;
  Timestamp timestamp = 0.0;
  std::shared_ptr<const FeatureSet> features;
  std::vector<double> depths;         // measured depth x current scale correction
  std::vector<double> depth_sigmas;   // their sigma_d (noise model x reliability), 0 = none
  std::vector<MapPoint*> map_points;  // matches, nullptr = none
  std::vector<bool> outliers;         // set by pose optimisation
  std::vector<bool> dynamic;          // flagged by the motion consistency check: never mapped
  Rigid3d T_cam_world;
  bool has_pose = false;
  KeyFrame* reference_keyframe = nullptr;

  std::size_t size() const { return features ? features->size() : 0; }
  void ClearMatches();
  int NumMatches() const;
  int NumInlierMatches() const;
  // Point i in the camera frame from its (corrected) depth; requires depths[i] > 0.
  Vec3d PointInCamera(int i, const PinholeCamera& camera) const;
  Vec3d camera_center() const { return T_cam_world.Inverse().translation(); }
  std::vector<int> FeaturesInArea(double x, double y, double radius, int min_level = -1,
                                  int max_level = -1) const;
};

}  // namespace dropd::slam
