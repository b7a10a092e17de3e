#include "dropd/viewer/snapshot_builder.h"

#include <utility>

namespace dropd::viewer {
namespace {

// Weight of the newest frame interval in the FPS average: smooth over ~10 frames, so the number
// on the page is readable yet follows a change of speed within a second or two.
constexpr double kFpsSmoothing = 0.1;

Snapshot CopyFrame(const frontend::FeatureFrame& frame, const slam::TrackingResult& result) {
  Snapshot s;
  s.frame_index = frame.index;
  s.timestamp = frame.timestamp;
  s.state = slam::TrackingStateName(result.state);
  s.method = result.method;
  s.inliers = result.inliers;
  s.image = (frame.color.empty() ? frame.gray : frame.color).clone();
  s.dynamic_mask = frame.dynamic_mask.clone();
  s.keypoints = frame.keypoints;
  s.has_depth.reserve(frame.depths.size());
  for (double d : frame.depths) s.has_depth.push_back(d > 0.0);
  s.dropped_by_geometry = result.dropped_by_geometry;
  s.T_world_cam = result.T_world_cam;
  return s;
}

}  // namespace

void CopyMap(const slam::SlamSystem& slam, Snapshot* s) {
  const std::vector<slam::MapPointExport> points = slam.MapPoints();
  s->map_points.clear();
  s->map_points.reserve(points.size());
  for (const auto& p : points) s->map_points.push_back({p.position.cast<float>(), p.color});
  s->total_map_points = points.size();
  s->keyframes.clear();
  for (const auto& pose : slam.KeyFrameTrajectory()) s->keyframes.push_back(pose.T_world_cam);
  s->trajectory.clear();
  for (const auto& pose : slam.CameraTrajectory()) {
    s->trajectory.push_back(pose.T_world_cam.translation().cast<float>());
  }
}

SnapshotBuilder::SnapshotBuilder(double publish_hz, SnapshotSlot* slot)
    : slot_(slot), limiter_(publish_hz) {}

void SnapshotBuilder::UpdateFps(RateLimiter::Clock::time_point now) {
  if (last_frame_time_) {
    const double dt = std::chrono::duration<double>(now - *last_frame_time_).count();
    if (dt > 0.0) fps_ = fps_ == 0.0 ? 1.0 / dt : (1.0 - kFpsSmoothing) * fps_ + kFpsSmoothing / dt;
  }
  last_frame_time_ = now;
}

void SnapshotBuilder::Offer(const frontend::FeatureFrame& frame, const slam::TrackingResult& result,
                            const slam::SlamSystem& slam) {
  const auto now = RateLimiter::Clock::now();
  UpdateFps(now);
  if (!limiter_.Accept(now)) return;
  auto snapshot = std::make_shared<Snapshot>(CopyFrame(frame, result));
  snapshot->tracking_fps = fps_;
  CopyMap(slam, snapshot.get());
  last_ = snapshot;
  slot_->Publish(std::move(snapshot));
}

void SnapshotBuilder::PublishFinal(const slam::SlamSystem& slam) {
  auto snapshot = last_ ? std::make_shared<Snapshot>(*last_) : std::make_shared<Snapshot>();
  CopyMap(slam, snapshot.get());
  snapshot->finished = true;
  snapshot->tracking_fps = fps_;
  last_ = snapshot;
  slot_->Publish(std::move(snapshot));
}

}  // namespace dropd::viewer
