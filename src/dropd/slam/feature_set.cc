#include "dropd/slam/feature_set.h"

#include <algorithm>

namespace dropd::slam {

std::shared_ptr<const FeatureSet> FeatureSet::FromFeatureFrame(const frontend::FeatureFrame& frame,
                                                               const PinholeCamera& camera,
                                                               int num_levels,
                                                               double grid_cell_px) {
  auto set = std::make_shared<FeatureSet>();
  const std::size_t n = frame.keypoints.size();
  set->keypoints.reserve(n);
  set->raw_keypoints.reserve(n);
  set->levels.reserve(n);
  set->angles.reserve(n);
  set->colors.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const cv::KeyPoint& kp = frame.keypoints[i];
    const Vec2d raw(kp.pt.x, kp.pt.y);
    set->raw_keypoints.push_back(raw);
    set->keypoints.push_back(frame.undistorted.size() == n ? frame.undistorted[i]
                                                           : camera.UndistortPixel(raw));
    set->levels.push_back(std::clamp(kp.octave, 0, num_levels - 1));
    set->angles.push_back(kp.angle);
    cv::Vec3b color(128, 128, 128);
    if (!frame.color.empty()) {
      const int x = std::clamp(static_cast<int>(kp.pt.x + 0.5f), 0, frame.color.cols - 1);
      const int y = std::clamp(static_cast<int>(kp.pt.y + 0.5f), 0, frame.color.rows - 1);
      color = frame.color.at<cv::Vec3b>(y, x);
    }
    set->colors.push_back(color);
  }
  set->descriptors = DescriptorsFromMat(frame.descriptors);
  set->depths = frame.depths.size() == n ? frame.depths : std::vector<double>(n, 0.0);
  set->descriptors.resize(n);
  set->grid = FeatureGrid(set->keypoints, camera.width(), camera.height(), grid_cell_px);
  set->depth_skipped = frame.depth_skipped;
  return set;
}

std::shared_ptr<const FeatureSet> FeatureSet::Subset(const std::vector<int>& keep, int width,
                                                     int height) const {
  auto set = std::make_shared<FeatureSet>();
  for (int i : keep) {
    set->keypoints.push_back(keypoints[i]);
    set->raw_keypoints.push_back(raw_keypoints[i]);
    set->levels.push_back(levels[i]);
    set->angles.push_back(angles[i]);
    set->descriptors.push_back(descriptors[i]);
    set->depths.push_back(depths[i]);
    set->colors.push_back(colors[i]);
  }
  set->grid = FeatureGrid(set->keypoints, width, height, grid.cell_size());
  set->depth_skipped = depth_skipped;
  return set;
}

std::vector<int> FeatureSet::FeaturesInArea(double x, double y, double radius, int min_level,
                                            int max_level) const {
  std::vector<int> indices = grid.Query(keypoints, x, y, radius);
  if (min_level < 0 && max_level < 0) return indices;
  std::vector<int> filtered;
  for (int i : indices) {
    if (min_level >= 0 && levels[i] < min_level) continue;
    if (max_level >= 0 && levels[i] > max_level) continue;
    filtered.push_back(i);
  }
  return filtered;
}

}  // namespace dropd::slam
