// End to end through the SLAM system on a synthetic world whose "network" depth is right in shape
// but whose scale drifts with where the camera is (FastDepth on photo_corridor: prediction / truth
// 1.08 at the start, 1.66 four metres on). The default depth scale mode (auto) must follow the map
// once the camera has left the place where the map began, and leave the depth as predicted
// before that, for a hovering camera (whose map's depths are the network's own priors), and for
// sensor depth.

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>

#include "dropd/eval/ate.h"
#include "dropd/slam/slam_system.h"
#include "common/trajectory_extent.h"
#include "synthetic_features.h"

namespace dropd::slam {
namespace {

using testing::PathLength;
using testing::SyntheticWorld;
using testing::SyntheticWorldOptions;

constexpr double kFps = 30.0;
constexpr double kDistance = 2.5;  // m, out along the room's x axis (towards a wall) and back
constexpr double kDrift = 0.5;     // the prediction is 50 % too far at the far end
// The room is 6 m wide: the first keyframe sees the far wall at ~4.2 m, so the camera gets half
// a scene depth from its start (the default, 1, suits the photo suite's scenes).
constexpr double kFollowAfterTravel = 0.5;

struct Outcome {
  io::Trajectory estimate;
  std::vector<double> depth_scales;  // TrackingResult::depth_scale per frame
  std::vector<double> travelled;     // true distance from the first pose / kDistance
  double ate_sim3 = 0.0;
  double path = 0.0;
  double frozen_ate = 0.0;
  int lost = 0;
};

Outcome RunDrift(const io::Trajectory& truth, DepthScaleMode mode, bool sensor = false,
                 const std::function<void(SystemOptions&)>& configure = {}) {
  SyntheticWorldOptions world_options;
  if (!sensor)
    world_options.depth_model = [](const Vec3d&, const Vec3d& p_cam) { return p_cam.z(); };
  world_options.depth_noise_rel = 0.02;
  world_options.num_points = 3000;
  SyntheticWorld world(world_options);
  SystemOptions options;
  options.loop.enabled = false;
  options.relocalisation = false;
  options.tracking.depth_scale.mode = mode;
  options.tracking.depth_scale.follow_after_travel = kFollowAfterTravel;
  if (configure) configure(options);
  SlamSystem system(options, world.camera(), sensor, nullptr);
  Outcome outcome;
  const Vec3d start = truth.front().T_world_cam.translation();
  for (const io::StampedPose& pose : truth) {
    frontend::FeatureFrame frame = world.Observe(outcome.travelled.size(), pose);
    const double away = (pose.T_world_cam.translation() - start).norm() / kDistance;
    for (std::size_t k = 0; k < frame.depths.size(); ++k) {
      frame.depths[k] *= 1.0 + kDrift * away;
      if (frame.depths[k] > 0.0) frame.points_cam[k] *= 1.0 + kDrift * away;
    }
    const TrackingResult result = system.Track(frame);
    outcome.lost += result.state == TrackingState::kLost;
    outcome.depth_scales.push_back(result.depth_scale);
    outcome.travelled.push_back(away);
  }
  system.Finish();
  outcome.estimate = system.CameraTrajectory();
  eval::AteOptions ate;
  ate.align = eval::AteOptions::kSim3;
  outcome.ate_sim3 = eval::ComputeAte(truth, outcome.estimate, ate).rmse;
  outcome.path = PathLength(truth);
  outcome.frozen_ate = testing::FirstPoseFrozenAte(truth);  // unaligned: nothing to align
  return outcome;
}

TEST(DepthScaleDriftTest, AutoScaleFollowsTheMapOnceTheCameraHasTravelled) {
  const io::Trajectory truth = SyntheticWorld::MakeOutAndBack(180, kFps, kDistance, 0.2);
  const Outcome raw = RunDrift(truth, DepthScaleMode::kRaw);
  const Outcome followed = RunDrift(truth, DepthScaleMode::kAuto);
  std::printf(
      "scale drift %.0f %%, path %.2f m, sim3 ATE: raw %.2f mm, auto %.2f mm, frozen %.1f mm\n",
      100 * kDrift, followed.path, 1000 * raw.ate_sim3, 1000 * followed.ate_sim3,
      1000 * followed.frozen_ate);
  EXPECT_EQ(followed.lost, 0);
  int untouched = 0, followed_far = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    // The gate opens at half of the first keyframe's ~4.2 m median depth, i.e. ~0.84 of kDistance.
    // Once open, the gate stays open (the way back keeps following).
    const bool outbound = i < truth.size() / 2;
    if (outbound && followed.travelled[i] < 0.6) {
      EXPECT_EQ(followed.depth_scales[i], 1.0) << "frame " << i << " is still near the start";
      ++untouched;
    }
    if (followed.travelled[i] > 0.95) {
      // Far end: the prediction is ~1.5x too far and the map, begun at the network's start
      // scale, says so; the smoothed factor (raw: 1) closes in on 1 / 1.5. Measured 0.78 -> 0.73.
      EXPECT_LT(followed.depth_scales[i], 0.8) << "frame " << i;
      EXPECT_GT(followed.depth_scales[i], 1.0 / (1.0 + kDrift) - 0.05) << "frame " << i;
      ++followed_far;
    }
  }
  EXPECT_GT(untouched, 20);
  EXPECT_GT(followed_far, 5);
  // Measured: raw 3.6 mm, auto 3.0 mm on a 5.36 m path. This world's geometry (3000 points on
  // four walls) already keeps raw depth within 0.1 % of the path, so the gain is modest here; on
  // photo_corridor seed 2 it is 3.6 -> 2.4 mm (docs/results.md).
  EXPECT_LT(followed.ate_sim3, 0.9 * raw.ate_sim3);
  EXPECT_LT(followed.ate_sim3, 0.001 * followed.path);
  EXPECT_GT(followed.frozen_ate, 5.0 * 0.001 * followed.path) << "a frozen camera must fail";
}

TEST(DepthScaleDriftTest, AutoScaleLeavesAHoveringCameraAndSensorDepthAsTheyAre) {
  // 10 cm ellipse in a 6 m room: the camera never gets far from its start, so auto must not touch
  // the depth: the same trajectory as raw, pose for pose.
  const io::Trajectory hovering = SyntheticWorld::MakeTrajectory(90, kFps, 0.1, 0.3);
  const Outcome raw = RunDrift(hovering, DepthScaleMode::kRaw);
  const Outcome followed = RunDrift(hovering, DepthScaleMode::kAuto);
  ASSERT_EQ(raw.estimate.size(), followed.estimate.size());
  for (std::size_t i = 0; i < raw.estimate.size(); ++i) {
    EXPECT_LT(raw.estimate[i].T_world_cam.DistanceTo(followed.estimate[i].T_world_cam), 1e-12)
        << "frame " << i;
  }
  // map_consistent rescales from the first tracked frame on: the same run is not the same.
  const Outcome always = RunDrift(hovering, DepthScaleMode::kMapConsistent);
  double changed = 0.0;
  for (double s : always.depth_scales) changed = std::max(changed, std::abs(s - 1.0));
  EXPECT_GT(changed, 1e-4);
  // Sensor depth is metric: auto never rescales it, however far the camera goes.
  const io::Trajectory path = SyntheticWorld::MakeOutAndBack(180, kFps, kDistance, 0.2);
  const Outcome sensor = RunDrift(path, DepthScaleMode::kAuto, /*sensor=*/true);
  for (double s : sensor.depth_scales) EXPECT_EQ(s, 1.0);
}

TEST(DepthScaleDriftTest, AutoScaleFollowsFromTheFirstFrameWhereTheNetworkDeclaresAWideError) {
  // Priors 30 % wide (FastDepth declares 0.3): auto follows the map from the first frame, even on
  // a hovering camera, i.e. it is map_consistent pose for pose; with the rule off (0) it is raw.
  const io::Trajectory hovering = SyntheticWorld::MakeTrajectory(90, kFps, 0.1, 0.3);
  const auto wide = [](SystemOptions& o) { o.depth_noise.predicted_relative = 0.3; };
  const auto wide_rule_off = [](SystemOptions& o) {
    o.depth_noise.predicted_relative = 0.3;
    o.tracking.depth_scale.follow_from_start_relative_sigma = 0.0;
  };
  const Outcome followed = RunDrift(hovering, DepthScaleMode::kAuto, false, wide);
  const Outcome consistent = RunDrift(hovering, DepthScaleMode::kMapConsistent, false, wide);
  const Outcome gated = RunDrift(hovering, DepthScaleMode::kAuto, false, wide_rule_off);
  const Outcome raw = RunDrift(hovering, DepthScaleMode::kRaw, false, wide);
  ASSERT_EQ(followed.estimate.size(), consistent.estimate.size());
  ASSERT_EQ(gated.estimate.size(), raw.estimate.size());
  double moved = 0.0;
  for (std::size_t i = 0; i < followed.estimate.size(); ++i) {
    EXPECT_LT(followed.estimate[i].T_world_cam.DistanceTo(consistent.estimate[i].T_world_cam),
              1e-12)
        << "frame " << i;
    EXPECT_EQ(followed.depth_scales[i], consistent.depth_scales[i]) << "frame " << i;
    EXPECT_LT(gated.estimate[i].T_world_cam.DistanceTo(raw.estimate[i].T_world_cam), 1e-12)
        << "frame " << i;
    moved = std::max(moved, std::abs(followed.depth_scales[i] - 1.0));
  }
  EXPECT_GT(moved, 1e-4) << "the factor must have followed the map";
  for (double s : gated.depth_scales) EXPECT_EQ(s, 1.0);
  // Sensor depth is metric whatever width is configured.
  const Outcome sensor = RunDrift(hovering, DepthScaleMode::kAuto, /*sensor=*/true, wide);
  for (double s : sensor.depth_scales) EXPECT_EQ(s, 1.0);
}

}  // namespace
}  // namespace dropd::slam
