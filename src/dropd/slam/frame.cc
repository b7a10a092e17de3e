#include "dropd/slam/frame.h"

#include "dropd/slam/map_point.h"

namespace dropd::slam {

Frame::Frame(std::size_t frame_id, Timestamp stamp, std::shared_ptr<const FeatureSet> feature_set)
    : id(frame_id), timestamp(stamp), features(std::move(feature_set)) {
  depths = features->depths;
  map_points.assign(features->size(), nullptr);
  outliers.assign(features->size(), false);
  dynamic.assign(features->size(), false);
}

void Frame::ClearMatches() {
  std::fill(map_points.begin(), map_points.end(), nullptr);
  std::fill(outliers.begin(), outliers.end(), false);
}

int Frame::NumMatches() const {
  int n = 0;
  for (const MapPoint* mp : map_points) n += mp != nullptr;
  return n;
}

int Frame::NumInlierMatches() const {
  int n = 0;
  for (std::size_t i = 0; i < map_points.size(); ++i) n += map_points[i] != nullptr && !outliers[i];
  return n;
}

Vec3d Frame::PointInCamera(int i, const PinholeCamera& camera) const {
  return camera.BackprojectUndistorted(features->keypoints[i], depths[i]);
}

std::vector<int> Frame::FeaturesInArea(double x, double y, double radius, int min_level,
                                       int max_level) const {
  return features->FeaturesInArea(x, y, radius, min_level, max_level);
}

}  // namespace dropd::slam
