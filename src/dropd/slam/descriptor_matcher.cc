#include "dropd/slam/descriptor_matcher.h"

#include <limits>

#include "dropd/core/so3.h"
#include "dropd/slam/keyframe.h"
#include "dropd/slam/map_point.h"
#include "dropd/slam/rotation_histogram.h"

namespace dropd::slam {
namespace {

struct Best {
  int index = -1;
  int distance = std::numeric_limits<int>::max();
  int second = std::numeric_limits<int>::max();

  void Offer(int idx, int d) {
    if (d < distance) {
      second = distance;
      distance = d;
      index = idx;
    } else if (d < second) {
      second = d;
    }
  }
};

// Minimum distance (px at level 0) of a candidate from the epipole: close to it the epipolar
// constraint does not discriminate and depth is ill-conditioned.
constexpr double kMinEpipoleDistancePx = 10.0;

}  // namespace

DescriptorMatcher::DescriptorMatcher(const MatcherOptions& options, const ScalePyramid& pyramid)
    : options_(options), pyramid_(pyramid) {}

int DescriptorMatcher::MatchKeyFrameToFrame(const KeyFrame& keyframe, Frame& frame) const {
  const FeatureSet& kf_features = keyframe.features();
  const FeatureSet& fr_features = *frame.features;
  std::vector<int> best_distance_for_frame(frame.size(), std::numeric_limits<int>::max());
  std::vector<int> kf_index_for_frame(frame.size(), -1);
  for (std::size_t i = 0; i < keyframe.size(); ++i) {
    const MapPoint* mp = keyframe.map_point(static_cast<int>(i));
    if (mp == nullptr || mp->IsBad()) continue;
    Best best;
    for (std::size_t j = 0; j < frame.size(); ++j) {
      best.Offer(static_cast<int>(j), HammingDistance(kf_features.descriptors[i], fr_features.descriptors[j]));
    }
    if (best.index < 0 || best.distance > options_.max_distance_strict) continue;
    if (best.distance > options_.ratio_unguided * best.second) continue;
    if (best.distance < best_distance_for_frame[best.index]) {
      best_distance_for_frame[best.index] = best.distance;
      kf_index_for_frame[best.index] = static_cast<int>(i);
    }
  }
  RotationHistogram histogram(options_.orientation_bins);
  for (std::size_t j = 0; j < frame.size(); ++j) {
    const int i = kf_index_for_frame[j];
    if (i < 0) continue;
    histogram.Add(kf_features.angles[i], fr_features.angles[j], static_cast<int>(j));
  }
  if (options_.check_orientation) {
    for (int j : histogram.Outliers()) kf_index_for_frame[j] = -1;
  }
  int matches = 0;
  for (std::size_t j = 0; j < frame.size(); ++j) {
    const int i = kf_index_for_frame[j];
    if (i < 0) continue;
    frame.map_points[j] = keyframe.map_point(i);
    frame.outliers[j] = false;
    ++matches;
  }
  return matches;
}

std::vector<std::pair<int, int>> DescriptorMatcher::MatchForTriangulation(
    const KeyFrame& kf1, const KeyFrame& kf2, const PinholeCamera& camera) const {
  // Fundamental matrix F12 with x1^T F12 x2 = 0 for pixel coordinates.
  const Rigid3d T_1_2 = kf1.T_cam_world() * kf2.T_world_cam();
  const Mat3d R12 = T_1_2.RotationMatrix();
  const Vec3d t12 = T_1_2.translation();
  Mat3d K;
  K << camera.fx(), 0, camera.cx(), 0, camera.fy(), camera.cy(), 0, 0, 1;
  const Mat3d K_inv = K.inverse();
  const Mat3d F12 = K_inv.transpose() * so3::Hat(t12) * R12 * K_inv;
  // Epipole of camera 1 in image 2.
  const Vec3d c1_in_2 = kf2.T_cam_world() * kf1.camera_center();
  const Vec2d epipole2 = c1_in_2.z() > 0 ? camera.ProjectUndistorted(c1_in_2) : Vec2d(-1e9, -1e9);

  const FeatureSet& f1 = kf1.features();
  const FeatureSet& f2 = kf2.features();
  std::vector<int> best_for_2(kf2.size(), std::numeric_limits<int>::max());
  std::vector<int> match_of_2(kf2.size(), -1);
  for (std::size_t i = 0; i < kf1.size(); ++i) {
    if (kf1.map_point(static_cast<int>(i)) != nullptr) continue;
    const Vec3d x1 = f1.keypoints[i].homogeneous();
    const Vec3d line = F12.transpose() * x1;  // epipolar line in image 2
    const double line_norm2 = line.head<2>().squaredNorm();
    if (line_norm2 <= 0.0) continue;
    Best best;
    for (std::size_t j = 0; j < kf2.size(); ++j) {
      if (kf2.map_point(static_cast<int>(j)) != nullptr) continue;
      const int d = HammingDistance(f1.descriptors[i], f2.descriptors[j]);
      if (d > options_.max_distance_strict || d >= best.distance) continue;
      const int level2 = f2.levels[j];
      const double dist_epi = line.dot(f2.keypoints[j].homogeneous());
      if (dist_epi * dist_epi / line_norm2 > options_.epipolar_chi2 * pyramid_.sigma2[level2]) continue;
      if ((f2.keypoints[j] - epipole2).squaredNorm() <
          kMinEpipoleDistancePx * kMinEpipoleDistancePx * pyramid_.sigma2[level2]) {
        continue;
      }
      best.Offer(static_cast<int>(j), d);
    }
    if (best.index < 0) continue;
    if (best.distance < best_for_2[best.index]) {
      best_for_2[best.index] = best.distance;
      match_of_2[best.index] = static_cast<int>(i);
    }
  }
  RotationHistogram histogram(options_.orientation_bins);
  for (std::size_t j = 0; j < kf2.size(); ++j) {
    if (match_of_2[j] >= 0) histogram.Add(f1.angles[match_of_2[j]], f2.angles[j], static_cast<int>(j));
  }
  if (options_.check_orientation) {
    for (int j : histogram.Outliers()) match_of_2[j] = -1;
  }
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t j = 0; j < kf2.size(); ++j) {
    if (match_of_2[j] >= 0) pairs.emplace_back(match_of_2[j], static_cast<int>(j));
  }
  return pairs;
}

}  // namespace dropd::slam
