#pragma once

// Runs on the tracking thread after each tracked frame and decides, cheaply, whether to hand a new
// Snapshot to the viewer: at most ViewerOptions::publish_hz times a second (rate_limiter.h). Only
// then does it copy the frame, its keypoints and the map out of the SLAM system (one short map
// lock per copy); everything costly (drawing, JPEG, JSON) is left to the HTTP threads.

#include <chrono>
#include <memory>
#include <optional>

#include "dropd/frontend/feature_frame.h"
#include "dropd/slam/slam_system.h"
#include "dropd/slam/tracking_state.h"
#include "dropd/viewer/rate_limiter.h"
#include "dropd/viewer/snapshot_slot.h"

namespace dropd::viewer {

class SnapshotBuilder {
 public:
  SnapshotBuilder(double publish_hz, SnapshotSlot* slot);

  // Call once per tracked frame, on the thread that tracks.
  void Offer(const frontend::FeatureFrame& frame, const slam::TrackingResult& result,
             const slam::SlamSystem& slam);

  // After the run: the final map (after loop closing and global BA) with the last frame shown,
  // marked finished, published whatever the rate.
  void PublishFinal(const slam::SlamSystem& slam);

 private:
  void UpdateFps(RateLimiter::Clock::time_point now);

  SnapshotSlot* slot_;
  RateLimiter limiter_;
  std::optional<RateLimiter::Clock::time_point> last_frame_time_;
  double fps_ = 0.0;
  std::shared_ptr<const Snapshot> last_;
};

// The map part of a snapshot (points, keyframes, trajectory), copied from `slam`.
void CopyMap(const slam::SlamSystem& slam, Snapshot* snapshot);

}  // namespace dropd::viewer
