#pragma once

// A 3D landmark in the world frame with the keyframes that observe it. Its representative
// descriptor is the medoid of its observations' descriptors; its mean viewing direction and the
// distance range in which it can be re-detected (scale invariance of the detector) drive
// projection-guided matching.
//
// Thread safety: MapPoint has no lock of its own. Every access happens under Map::mutex(), which the
// tracker and the local mapper take around each map operation (see map.h).

#include <map>
#include <opencv2/core.hpp>

#include "dropd/core/types.h"
#include "dropd/slam/descriptor.h"
#include "dropd/slam/keyframe_order.h"
#include "dropd/slam/scale_pyramid.h"

namespace dropd::slam {

class KeyFrame;

class MapPoint {
 public:
  using ObservationMap = std::map<KeyFrame*, int, KeyFrameIdLess>;

  MapPoint(std::size_t id, const Vec3d& position_world, KeyFrame* reference, cv::Vec3b color);

  std::size_t id() const { return id_; }
  const Vec3d& position() const { return position_; }
  void SetPosition(const Vec3d& p) { position_ = p; }
  const Vec3d& normal() const { return normal_; }
  const Descriptor& descriptor() const { return descriptor_; }
  // Restores a saved descriptor (map_serializer.h); otherwise use ComputeDistinctiveDescriptor().
  void SetDescriptor(const Descriptor& descriptor) { descriptor_ = descriptor; }
  cv::Vec3b color() const { return color_; }
  KeyFrame* reference_keyframe() const { return reference_; }
  std::size_t first_keyframe_id() const { return first_keyframe_id_; }

  void AddObservation(KeyFrame* keyframe, int index);
  // Removes the observation; the point becomes bad when what is left cannot fix it (no
  // observation, or a single one without depth).
  void EraseObservation(KeyFrame* keyframe);
  const ObservationMap& observations() const { return observations_; }
  int NumObservations() const { return static_cast<int>(observations_.size()); }
  // Observations weighted like ORB-SLAM's stereo/RGB-D count: one with measured depth counts 2,
  // because depth alone already fixes the point.
  int ObservationScore() const;
  // Sine of the widest angle between the reference keyframe's ray to the point and another
  // observer's: 0 for a point only one keyframe sees (its depth is then the network's prior alone),
  // and the denominator of its triangulation uncertainty, distance x pixel sigma / (f x sine).
  double MaxParallaxSine() const;
  bool IsObservedBy(const KeyFrame* keyframe) const;
  int IndexIn(const KeyFrame* keyframe) const;

  // Marks the point bad and detaches it from all keyframes.
  void SetBad();
  bool IsBad() const { return bad_; }
  // Merges this point into `other` (duplicate found by fusion) and marks this one bad.
  void ReplaceWith(MapPoint* other);
  MapPoint* replaced_by() const { return replaced_by_; }

  void ComputeDistinctiveDescriptor();
  // Updates the mean viewing direction and [min, max] re-detection distance from the observations.
  void UpdateNormalAndDepth(const ScalePyramid& pyramid);
  double min_distance() const { return min_distance_; }
  double max_distance() const { return max_distance_; }
  // Pyramid level at which the point is expected to be detected from `distance`.
  int PredictLevel(double distance, const ScalePyramid& pyramid) const;

  void IncreaseVisible(int n = 1) { visible_ += n; }
  void IncreaseFound(int n = 1) { found_ += n; }
  double FoundRatio() const { return visible_ > 0 ? static_cast<double>(found_) / visible_ : 0.0; }

  // Tracking bookkeeping: last frame that matched / projected the point (avoids duplicates).
  std::size_t last_frame_seen = static_cast<std::size_t>(-1);
  std::size_t last_frame_projected = static_cast<std::size_t>(-1);
  std::size_t fuse_candidate_for_keyframe = static_cast<std::size_t>(-1);
  std::size_t local_ba_for_keyframe = static_cast<std::size_t>(-1);

 private:
  std::size_t id_;
  Vec3d position_;
  Vec3d normal_ = Vec3d::Zero();
  Descriptor descriptor_;
  cv::Vec3b color_;
  KeyFrame* reference_;
  std::size_t first_keyframe_id_;
  ObservationMap observations_;
  double min_distance_ = 0.0;
  double max_distance_ = 0.0;
  int visible_ = 1;
  int found_ = 1;
  bool bad_ = false;
  MapPoint* replaced_by_ = nullptr;
};

}  // namespace dropd::slam
