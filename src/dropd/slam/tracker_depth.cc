// Tracker: the depth side of tracking a frame, kept apart from tracker.cc's matching and keyframe
// logic. Depths are scale-corrected (map-consistent mode), each keypoint's sigma_d comes from the
// noise model times the online reliability factor of its image region, and after the frame is
// tracked both estimates are updated from its inlier matches before the pose is refined once more.

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>

#include "dropd/core/statistics.h"
#include "dropd/slam/keyframe.h"
#include "dropd/slam/map_point.h"
#include "dropd/slam/tracker.h"

namespace dropd::slam {

void Tracker::ApplyDepthScale(Frame& frame, double factor) const {
  const auto& raw = frame.features->depths;
  for (std::size_t i = 0; i < frame.size(); ++i) frame.depths[i] = raw[i] * factor;
}

double Tracker::DepthSigma(const Frame& frame, int i) const {
  if (!frame.depth_sigmas.empty() && frame.depth_sigmas[i] > 0.0) return frame.depth_sigmas[i];
  const int level = frame.features->levels[i];
  return depth_noise_.Sigma(frame.depths[i], depth_is_sensor_, std::sqrt(pyramid_.sigma2[level]));
}

void Tracker::AssignDepthSigmas(Frame& frame) const {
  const bool adaptive = options_.depth_reliability.enabled && !depth_is_sensor_;
  frame.depth_sigmas.assign(frame.size(), 0.0);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const double d = frame.depths[i];
    if (!depth_noise_.HasPrior(d)) continue;
    const int level = frame.features->levels[i];
    const double sigma = depth_noise_.Sigma(d, depth_is_sensor_, std::sqrt(pyramid_.sigma2[level]));
    frame.depth_sigmas[i] =
        adaptive ? sigma * reliability_.Factor(frame.features->keypoints[i]) : sigma;
  }
}

double Tracker::PointPixelVariance(const MapPoint& mp, const Frame& frame) const {
  const KeyFrame* ref = mp.reference_keyframe();
  if (ref == nullptr || ref->IsBad()) return 0.0;
  const Vec3d ray = mp.position() - ref->camera_center();
  const double distance = ray.norm();
  if (!(distance > 0.0)) return 0.0;
  const Vec3d dir = ray / distance;
  // Along its reference ray the point is known to sigma_d from the network, or better where other
  // keyframes see it with parallax: distance x (pixel sigma / f) / sin(widest parallax).
  const double depth = (ref->T_cam_world() * mp.position()).z();
  double sigma = depth > 0.0 ? depth_noise_.Sigma(depth, depth_is_sensor_) : distance;
  const double max_sin = mp.MaxParallaxSine();
  if (max_sin > 0.0) sigma = std::min(sigma, distance / (camera_.fx() * max_sin));
  const Vec3d p = frame.T_cam_world * mp.position();
  if (p.z() <= 0.0) return 0.0;
  const Vec2d shift = camera_.ProjectionJacobian(p) * (frame.T_cam_world.rotation() * dir) * sigma;
  return shift.squaredNorm();
}

bool Tracker::FollowsMapScale(const Frame& frame) {
  if (following_map_scale_) return true;
  if (depth_is_sensor_ || !travel_origin_ || !(travel_origin_depth_ > 0.0)) return false;
  const double travel = (frame.camera_center() - *travel_origin_).norm();
  if (travel < options_.depth_scale.follow_after_travel * travel_origin_depth_) return false;
  following_map_scale_ = true;
  spdlog::info(
      "frame {}: the camera is {:.2f} m from the first keyframe ({:.1f} x its median depth): depth "
      "scale follows the map from here",
      frame.id, travel, travel / travel_origin_depth_);
  return true;
}

void Tracker::StartTravel(const Frame& frame) {
  std::vector<double> depths;
  for (double d : frame.depths) {
    if (d > 0.0) depths.push_back(d);
  }
  travel_origin_ = frame.camera_center();
  travel_origin_depth_ = depths.empty() ? 0.0 : stats::Median(depths);
  following_map_scale_ = FollowsFromStart();
}

bool Tracker::FollowsFromStart() const {
  const double threshold = options_.depth_scale.follow_from_start_relative_sigma;
  if (depth_is_sensor_ || options_.depth_scale.mode != DepthScaleMode::kAuto || threshold <= 0.0)
    return false;
  const double width = depth_noise_.options().predicted_relative;
  if (width < threshold) return false;
  spdlog::info(
      "depth priors {:.0f} % wide (>= {:.0f} %): the depth scale follows the map from the first "
      "frame",
      100.0 * width, 100.0 * threshold);
  return true;
}

bool Tracker::UpdateDepthScale(Frame& frame) {
  const DepthScaleMode mode = options_.depth_scale.mode;
  if (mode == DepthScaleMode::kAuto) {
    if (!FollowsMapScale(frame)) return false;
  } else if (mode != DepthScaleMode::kMapConsistent) {
    return false;
  }
  std::vector<double> map_depths;
  std::vector<double> raw_depths;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    MapPoint* mp = frame.map_points[i];
    const double raw = frame.features->depths[i];
    if (mp == nullptr || raw <= 0.0) continue;
    map_depths.push_back((frame.T_cam_world * mp->position()).z());
    raw_depths.push_back(raw);
  }
  const auto factor = depth_scale_.Update(map_depths, raw_depths);
  if (factor) ApplyDepthScale(frame, *factor);
  return factor.has_value();
}

bool Tracker::UpdateDepthReliability(const Frame& frame) {
  std::vector<DepthReliabilityEstimator::Sample> samples;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const MapPoint* mp = frame.map_points[i];
    if (mp == nullptr || frame.outliers[i] || frame.depths[i] <= 0.0) continue;
    if (mp->NumObservations() < options_.depth_reliability.min_point_observations) continue;
    const double map_depth = (frame.T_cam_world * mp->position()).z();
    samples.push_back({frame.features->keypoints[i], frame.depths[i], map_depth});
  }
  return reliability_.Update(samples);
}

void Tracker::UpdateDepth(Frame& frame) {
  bool changed = UpdateDepthScale(frame);
  if (options_.depth_reliability.enabled && !depth_is_sensor_)
    changed = UpdateDepthReliability(frame) || changed;
  if (!changed) return;
  AssignDepthSigmas(frame);
  // The pose was estimated with the previous factor and sigmas; refine it with the new ones.
  OptimizePose(frame);
}

}  // namespace dropd::slam
