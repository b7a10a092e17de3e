// End to end through the SLAM system on a synthetic world whose "network" depth is wrong in shape,
// not only in scale: far range compressed, planes bent (a view-dependent bowl), and a poster wall
// given the depth of what it shows. Today's fixed-sigma joint prior ("fixed", the paper's use)
// holds the map in that shape; the doubting back end ("doubt") must let multi-view geometry win.

#include <gtest/gtest.h>

#include <cstdio>

#include "dropd/eval/ate.h"
#include "dropd/slam/depth_prior_preset.h"
#include "dropd/slam/slam_system.h"
#include "synthetic_features.h"

namespace dropd::slam {
namespace {

using testing::SyntheticWorld;
using testing::SyntheticWorldOptions;

constexpr int kFrames = 180;

// Predicted depth of a point: exact at 2 m, compressed beyond (z / (1 + z / 4)), bent by up to
// ~9 % towards the image border, and a poster on the wall x = +3 m reported 30 % too near.
double StructuredDepth(const Vec3d& p_world, const Vec3d& p_cam) {
  constexpr double kFarRange = 4.0;
  constexpr double kExactAt = 2.0;
  const double z = p_cam.z();
  double predicted = z / (1.0 + z / kFarRange) * (1.0 + kExactAt / kFarRange);
  const double u = p_cam.x() / z;
  const double v = p_cam.y() / z;
  predicted *= std::exp(0.25 * (u * u + v * v) - 0.03);
  const bool poster = p_world.x() > 2.9 && std::abs(p_world.y()) < 1.5;
  return poster ? 0.7 * predicted : predicted;
}

struct Outcome {
  double ate_sim3 = 0.0;
  double keyframe_ate_sim3 = 0.0;
  double path = 0.0;
  double frozen_ate_sim3 = 0.0;
  int lost = 0;
};

double PathLength(const io::Trajectory& t) {
  double length = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i)
    length += t[i].T_world_cam.DistanceTo(t[i - 1].T_world_cam);
  return length;
}

struct Setting {
  bool point_uncertainty = false;
  bool refine_frames = true;  // slam.frame_refinement.enabled (the default)
};

Outcome RunStructured(const std::string& preset, const Setting& setting = {}) {
  SyntheticWorldOptions world_options;
  world_options.depth_model = StructuredDepth;
  world_options.depth_noise_rel = 0.02;
  SyntheticWorld world(world_options);
  const io::Trajectory truth = SyntheticWorld::MakeTrajectory(kFrames, 30.0, 0.8, 0.3);
  SystemOptions options;
  options.loop.enabled = false;
  options.relocalisation = false;
  ApplyDepthPriorPreset(preset, &options.depth_noise, &options.tracking.depth_reliability);
  options.depth_noise.point_uncertainty_in_tracking = setting.point_uncertainty;
  options.tracking.frame_refinement.enabled = setting.refine_frames;
  SlamSystem system(options, world.camera(), /*depth_is_sensor=*/false, nullptr);
  Outcome outcome;
  for (int i = 0; i < kFrames; ++i) {
    outcome.lost += system.Track(world.Observe(i, truth[i])).state == TrackingState::kLost;
  }
  system.Finish();
  eval::AteOptions ate;
  ate.align = eval::AteOptions::kSim3;
  outcome.ate_sim3 = eval::ComputeAte(truth, system.CameraTrajectory(), ate).rmse;
  outcome.keyframe_ate_sim3 = eval::ComputeAte(truth, system.KeyFrameTrajectory(), ate).rmse;
  outcome.path = PathLength(truth);
  io::Trajectory frozen = truth;
  for (auto& pose : frozen) pose.T_world_cam = truth.front().T_world_cam;
  // A frozen camera has no extent to align; it sits at the truth's first pose.
  ate.align = eval::AteOptions::kNone;
  outcome.frozen_ate_sim3 = eval::ComputeAte(truth, frozen, ate).rmse;
  return outcome;
}

TEST(StructuredDepthTest, DoubtingBackEndBeatsFixedPriorsOnShapeErrors) {
  const Outcome doubt = RunStructured("doubt");
  const Outcome fixed = RunStructured("fixed");
  RecordProperty("doubt_ate_mm", std::to_string(1000 * doubt.ate_sim3));
  RecordProperty("fixed_ate_mm", std::to_string(1000 * fixed.ate_sim3));
  std::printf(
      "structured depth, %d frames, path %.2f m, sim3 ATE frames / keyframes: doubt %.1f / %.1f "
      "mm, "
      "fixed %.1f / %.1f mm, frozen camera %.1f mm\n",
      kFrames, doubt.path, 1000 * doubt.ate_sim3, 1000 * doubt.keyframe_ate_sim3,
      1000 * fixed.ate_sim3, 1000 * fixed.keyframe_ate_sim3, 1000 * doubt.frozen_ate_sim3);
  EXPECT_EQ(doubt.lost, 0);
  // Measured (sequential, deterministic): doubt 9.5 mm (18.7 without frame refinement), fixed
  // 69.6 mm on a 2.31 m path; exact depth gives 2.5-3.2 mm. The bound sits between with margin on
  // both sides.
  const double bound = 0.0125 * doubt.path;
  EXPECT_LT(doubt.ate_sim3, bound);
  EXPECT_GT(fixed.ate_sim3, bound) << "the shape error no longer hurts fixed priors: test too easy";
  EXPECT_GT(doubt.frozen_ate_sim3, 5.0 * bound) << "a frozen camera must fail the bound";
}

// slam.depth_noise.point_uncertainty_in_tracking (off by default): weighting each match by its map
// point's projected depth uncertainty makes the keyframes better and the frames between them worse
// (measured 2.9 vs 5.5 mm keyframes, 26.9 vs 9.5 mm frames; 47.8 vs 18.7 mm before frame
// refinement). Pinned here so a change in either
// direction is noticed and the default revisited.
TEST(StructuredDepthTest, PointUncertaintyInTrackingTradesFramesForKeyframes) {
  const Outcome plain = RunStructured("doubt");
  const Outcome weighted = RunStructured("doubt", {.point_uncertainty = true});
  std::printf("point uncertainty in tracking: keyframes %.1f vs %.1f mm, frames %.1f vs %.1f mm\n",
              1000 * weighted.keyframe_ate_sim3, 1000 * plain.keyframe_ate_sim3,
              1000 * weighted.ate_sim3, 1000 * plain.ate_sim3);
  EXPECT_LT(weighted.keyframe_ate_sim3, plain.keyframe_ate_sim3);
  EXPECT_GT(weighted.ate_sim3, plain.ate_sim3);
}

// slam.frame_refinement: frames between keyframes re-solved against the map once local BA has
// settled the points they matched. Without it the frames keep the error of the young, network-
// placed points they were tracked against.
TEST(StructuredDepthTest, FrameRefinementBringsFramesTowardsTheirKeyFrames) {
  const Outcome refined = RunStructured("doubt");
  const Outcome tracked = RunStructured("doubt", {.refine_frames = false});
  std::printf("frame refinement: frames %.1f vs %.1f mm (keyframes %.1f vs %.1f mm)\n",
              1000 * refined.ate_sim3, 1000 * tracked.ate_sim3, 1000 * refined.keyframe_ate_sim3,
              1000 * tracked.keyframe_ate_sim3);
  EXPECT_EQ(refined.lost, 0);
  EXPECT_LT(refined.ate_sim3, 0.7 * tracked.ate_sim3);
}

}  // namespace
}  // namespace dropd::slam
