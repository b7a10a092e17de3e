// End to end through the SLAM system on a synthetic world whose "network" depth is wrong in shape,
// not only in scale: far range compressed, planes bent (a view-dependent bowl), and a poster wall
// given the depth of what it shows. Today's fixed-sigma joint prior ("fixed", the paper's use)
// holds the map in that shape; the doubting back end ("doubt") must let multi-view geometry win.

#include <gtest/gtest.h>

#include <cstdio>
#include <optional>

#include "dropd/eval/ate.h"
#include "dropd/slam/depth_prior_preset.h"
#include "dropd/slam/slam_system.h"
#include "common/trajectory_extent.h"
#include "synthetic_features.h"

namespace dropd::slam {
namespace {

using testing::PathLength;
using testing::SyntheticWorld;
using testing::SyntheticWorldOptions;

constexpr int kFrames = 180;
constexpr double kDeclaredRelativeSigma = 0.3;  // perception/depth_presets.cc, FastDepth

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
  std::size_t keyframes = 0;
  int culled_keyframes = 0;
};

struct Setting {
  bool point_uncertainty = false;
  bool refine_frames = true;  // slam.frame_refinement.enabled (the default)
  int redundant_min_observers_predicted = LocalMapperOptions{}.redundant_min_observers_predicted;
  double radius = 0.8;  // m, of the camera's ellipse
  double yaw_rate = 0.3;
  int num_points = SyntheticWorldOptions{}.num_points;
  double keyframe_tracked_ratio = TrackerOptions{}.keyframe_tracked_ratio_predicted;
  double keyframe_baseline_ratio = TrackerOptions{}.keyframe_baseline_ratio_predicted;
  // Prior width overrides (unset: the preset's).
  std::optional<double> predicted_relative = std::nullopt;
  std::optional<double> evidence_gain = std::nullopt;
  std::optional<double> min_reliability_factor = std::nullopt;
};

Outcome RunStructured(const std::string& preset, const Setting& setting = {}) {
  SyntheticWorldOptions world_options;
  world_options.depth_model = StructuredDepth;
  world_options.depth_noise_rel = 0.02;
  world_options.num_points = setting.num_points;
  SyntheticWorld world(world_options);
  const io::Trajectory truth =
      SyntheticWorld::MakeTrajectory(kFrames, 30.0, setting.radius, setting.yaw_rate);
  SystemOptions options;
  options.loop.enabled = false;
  options.relocalisation = false;
  ApplyDepthPriorPreset(preset, &options.depth_noise, &options.tracking.depth_reliability);
  // This world's "network" is as wrong in shape as FastDepth, so the doubting back end gets the
  // width FastDepth declares, as the pipeline would give it (DepthEstimator::RelativeSigma).
  if (options.depth_noise.predicted_relative_from_model) {
    options.depth_noise.predicted_relative = kDeclaredRelativeSigma;
  }
  options.depth_noise.point_uncertainty_in_tracking = setting.point_uncertainty;
  options.tracking.frame_refinement.enabled = setting.refine_frames;
  options.mapping.redundant_min_observers_predicted = setting.redundant_min_observers_predicted;
  options.tracking.keyframe_tracked_ratio_predicted = setting.keyframe_tracked_ratio;
  options.tracking.keyframe_baseline_ratio_predicted = setting.keyframe_baseline_ratio;
  if (setting.predicted_relative)
    options.depth_noise.predicted_relative = *setting.predicted_relative;
  if (setting.evidence_gain) options.depth_noise.predicted_evidence_gain = *setting.evidence_gain;
  if (setting.min_reliability_factor) {
    options.tracking.depth_reliability.min_factor = *setting.min_reliability_factor;
  }
  SlamSystem system(options, world.camera(), /*depth_is_sensor=*/false, nullptr);
  Outcome outcome;
  for (int i = 0; i < kFrames; ++i) {
    outcome.lost += system.Track(world.Observe(i, truth[i])).state == TrackingState::kLost;
  }
  system.Finish();
  outcome.keyframes = system.NumKeyFrames();
  outcome.culled_keyframes = system.local_mapper().Stats().culled_keyframes;
  eval::AteOptions ate;
  ate.align = eval::AteOptions::kSim3;
  outcome.ate_sim3 = eval::ComputeAte(truth, system.CameraTrajectory(), ate).rmse;
  outcome.keyframe_ate_sim3 = eval::ComputeAte(truth, system.KeyFrameTrajectory(), ate).rmse;
  outcome.path = PathLength(truth);
  // A frozen camera has no extent to align; it sits at the truth's first pose.
  outcome.frozen_ate_sim3 = testing::FirstPoseFrozenAte(truth);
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
  // Measured (sequential, deterministic): doubt 2.7 mm (6.7 with the priors of 12 % before stop
  // 15, 9.5 before frames were re-solved against points two keyframes see, 18.7 without frame
  // refinement), fixed 64.4 mm on a 2.31 m path;
  // exact depth gives 2.5-3.2 mm. The bound sits between with margin on both sides.
  const double bound = 0.0125 * doubt.path;
  EXPECT_LT(doubt.ate_sim3, bound);
  EXPECT_GT(fixed.ate_sim3, bound) << "the shape error no longer hurts fixed priors: test too easy";
  EXPECT_GT(doubt.frozen_ate_sim3, 5.0 * bound) << "a frozen camera must fail the bound";
}

// slam.depth_noise.point_uncertainty_in_tracking (off by default): weighting each match by its map
// point's projected depth uncertainty. Until 2026-12-18 it made the keyframes better and the frames
// worse here (2.9 vs 5.5 mm keyframes, 26.9 vs 9.5 mm frames); since frames are re-solved against
// points two keyframes see and keyframes follow the baseline, both are better on this world
// (3.1 vs 6.2 mm keyframes, 4.1 vs 6.7 mm frames; with the wider priors of stop 15 1.3 vs 1.8 mm
// and 2.2 vs 2.7 mm) while the photo suite is mixed (corridor 2.3 -> 4.8 mm, room 2.3 -> 2.5,
// desk 0.8 -> 0.6: docs/results.md), hence still off. Pinned so a change in either direction is
// noticed and the default revisited.
TEST(StructuredDepthTest, PointUncertaintyInTrackingHelpsFramesAndKeyframesHere) {
  const Outcome plain = RunStructured("doubt");
  const Outcome weighted = RunStructured("doubt", {.point_uncertainty = true});
  std::printf("point uncertainty in tracking: keyframes %.1f vs %.1f mm, frames %.1f vs %.1f mm\n",
              1000 * weighted.keyframe_ate_sim3, 1000 * plain.keyframe_ate_sim3,
              1000 * weighted.ate_sim3, 1000 * plain.ate_sim3);
  EXPECT_LT(weighted.keyframe_ate_sim3, 0.85 * plain.keyframe_ate_sim3);
  EXPECT_LT(weighted.ate_sim3, 0.9 * plain.ate_sim3);
}

// slam.frame_refinement: frames between keyframes re-solved against the map once local BA has
// settled the points they matched. Without it the frames keep the error of the young, network-
// placed points they were tracked against (measured 6.7 vs 14.4 mm).
TEST(StructuredDepthTest, FrameRefinementBringsFramesTowardsTheirKeyFrames) {
  const Outcome refined = RunStructured("doubt");
  const Outcome tracked = RunStructured("doubt", {.refine_frames = false});
  std::printf("frame refinement: frames %.1f vs %.1f mm (keyframes %.1f vs %.1f mm)\n",
              1000 * refined.ate_sim3, 1000 * tracked.ate_sim3, 1000 * refined.keyframe_ate_sim3,
              1000 * tracked.keyframe_ate_sim3);
  EXPECT_EQ(refined.lost, 0);
  EXPECT_LT(refined.ate_sim3, 0.7 * tracked.ate_sim3);
}

// slam.mapping.redundant_min_observers_predicted: with predicted depth a keyframe is culled only
// once 20 others see its points (ORB-SLAM: 3), because each keyframe's prediction is a fresh
// measurement of the points' distance. Measured here: 40 vs 17 keyframes (0 vs 21 culled),
// 2.4 vs 3.7 mm sim3 (41 vs 17, 2.1 vs 4.0 mm with the wider priors of stop 15); on the photo suite
// up to 1.5x (docs/results.md).
TEST(StructuredDepthTest, PredictedDepthKeepsKeyFramesThatThreeOthersSee) {
  // Low parallax (a 10 cm ellipse) with keyframes whenever tracking drops below 95 % of the
  // reference's points: they share their points, and the 3-observer rule culls most of them.
  const Setting low_parallax{.radius = 0.1, .yaw_rate = 0.1, .keyframe_tracked_ratio = 0.95};
  Setting orb_rule = low_parallax;
  orb_rule.redundant_min_observers_predicted = 3;
  const Outcome kept = RunStructured("doubt", low_parallax);
  const Outcome orb = RunStructured("doubt", orb_rule);
  std::printf("culling at 20 / 3 observers: %zu / %zu keyframes (%d / %d culled), %.1f / %.1f mm\n",
              kept.keyframes, orb.keyframes, kept.culled_keyframes, orb.culled_keyframes,
              1000 * kept.ate_sim3, 1000 * orb.ate_sim3);
  EXPECT_LT(kept.culled_keyframes, orb.culled_keyframes);
  EXPECT_GT(kept.keyframes, orb.keyframes);
  EXPECT_LT(kept.ate_sim3, 0.8 * orb.ate_sim3);
}

// slam.tracking.keyframe_baseline_ratio_predicted: a keyframe once the camera has moved 5 % of the
// scene depth from the last one, so the views triangulate what the network got wrong. On a wide
// ellipse (1.5 m, 4.3 m of path) the tracked-ratio rule alone made 9 keyframes and 37.4 mm sim3,
// with the baseline rule 106 keyframes and 1.8 mm (10 / 87.7 vs 106 / 1.6 mm with the wider priors)
// (measured; on the 0.8 m ellipse 6.7 vs 7.0 mm, and with yaw 0.05 rad/s 5.0 vs 4.4 mm: the rule is
// no gain where the tracked ratio already inserts keyframes often).
TEST(StructuredDepthTest, WideBaselineKeyFramesLetTheViewsCorrectTheNetwork) {
  const Outcome wide = RunStructured("doubt", {.radius = 1.5, .keyframe_baseline_ratio = 0.05});
  const Outcome tracked_only =
      RunStructured("doubt", {.radius = 1.5, .keyframe_baseline_ratio = 0.0});
  std::printf(
      "baseline keyframes on / off: %zu / %zu keyframes, %.1f / %.1f mm (keyframes %.1f / "
      "%.1f mm)\n",
      wide.keyframes, tracked_only.keyframes, 1000 * wide.ate_sim3, 1000 * tracked_only.ate_sim3,
      1000 * wide.keyframe_ate_sim3, 1000 * tracked_only.keyframe_ate_sim3);
  EXPECT_EQ(wide.lost, 0);
  EXPECT_GT(wide.keyframes, tracked_only.keyframes);
  const double bound = 0.002 * wide.path;
  EXPECT_LT(wide.ate_sim3, bound);
  EXPECT_LT(wide.ate_sim3, 0.25 * tracked_only.ate_sim3);
  EXPECT_GT(wide.frozen_ate_sim3, 5.0 * bound) << "a frozen camera must fail the bound";
}

// slam.depth_noise.predicted_relative 0.3, predicted_evidence_gain 100 and
// slam.depth_reliability.min_factor 1 (were 0.12, 10, 0.75): priors as wide as the network's real
// error. A camera that hovers (a 10 cm ellipse) while it turns barely triangulates, and tight
// priors hold the keyframes where the network's shape error puts them. Measured (frames /
// keyframes sim3, 0.59 m path): wide 9.5 / 3.8 mm, old widths 17.8 / 12.4 mm; at yaw 0.1 9.4 vs
// 9.8 mm, on a 0.2 m ellipse 9.0 vs 16.1 mm (yaw 0.3) and 5.5 vs 7.5 mm (yaw 0.1). Where the
// camera travels (0.4 m ellipse, yaw 0.3) the old widths are better, 6.2 vs 8.4 mm, as on the
// photo suite's corridor (docs/results.md, "Priors as wide as the network's error").
TEST(StructuredDepthTest, WidePriorsLetAHoveringCameraFollowTheViews) {
  const Setting hovering{.radius = 0.1, .yaw_rate = 0.3};
  Setting old_widths = hovering;
  old_widths.predicted_relative = 0.12;
  old_widths.evidence_gain = 10.0;
  old_widths.min_reliability_factor = 0.75;
  const Outcome wide = RunStructured("doubt", hovering);
  const Outcome tight = RunStructured("doubt", old_widths);
  std::printf(
      "hovering, wide / old prior widths: frames %.1f / %.1f mm, keyframes %.1f / %.1f mm, "
      "path %.2f m\n",
      1000 * wide.ate_sim3, 1000 * tight.ate_sim3, 1000 * wide.keyframe_ate_sim3,
      1000 * tight.keyframe_ate_sim3, wide.path);
  EXPECT_EQ(wide.lost, 0);
  const double bound = 0.025 * wide.path;
  EXPECT_LT(wide.ate_sim3, bound);
  EXPECT_GT(tight.ate_sim3, bound) << "tight priors no longer hurt here: test too easy";
  EXPECT_LT(wide.keyframe_ate_sim3, 0.5 * tight.keyframe_ate_sim3);
  EXPECT_GT(wide.frozen_ate_sim3, 5.0 * bound) << "a frozen camera must fail the bound";
}

// slam.scale_anchor: with map-consistent depth scale the first keyframe fixes the map's scale;
// a network that starts 15 % too near (then settles around the truth) leaves the whole map 15 %
// small, which sim3 ATE hides and se3 ATE shows. Rescaling the finished map to the keyframes'
// median network scale must bring the unscaled error back to the shape error.
TEST(StructuredDepthTest, ScaleAnchorPutsTheMapAtTheNetworksScale) {
  auto run = [](bool anchor) {
    double frame_scale = 1.0;
    SyntheticWorldOptions world_options;
    world_options.depth_model = [&frame_scale](const Vec3d&, const Vec3d& p_cam) {
      return frame_scale * p_cam.z();
    };
    world_options.depth_noise_rel = 0.02;
    SyntheticWorld world(world_options);
    const io::Trajectory truth = SyntheticWorld::MakeTrajectory(kFrames, 30.0, 0.8, 0.3);
    SystemOptions options;
    options.loop.enabled = false;
    options.relocalisation = false;
    options.tracking.depth_scale.mode = DepthScaleMode::kMapConsistent;
    // Each frame's own estimate: the map then keeps the first frames' scale (0.85), which is what
    // the anchor must undo (with the default low-pass the map drifts half way back by itself).
    options.tracking.depth_scale.smoothing = 0.0;
    options.scale_anchor.enabled = anchor;
    options.scale_anchor.min_keyframes = 5;  // this short world makes 6-9 keyframes
    SlamSystem system(options, world.camera(), /*depth_is_sensor=*/false, nullptr);
    for (int i = 0; i < kFrames; ++i) {
      frame_scale = i < 10 ? 0.85 : 1.0 + 0.04 * std::sin(0.3 * i);
      system.Track(world.Observe(i, truth[i]));
    }
    system.Finish();
    eval::AteOptions ate;
    ate.align = eval::AteOptions::kSe3;
    std::pair<double, double> out{eval::ComputeAte(truth, system.CameraTrajectory(), ate).rmse,
                                  system.scale_correction()};
    return out;
  };
  const auto [anchored, factor] = run(true);
  const auto [plain, no_factor] = run(false);
  const io::Trajectory truth = SyntheticWorld::MakeTrajectory(kFrames, 30.0, 0.8, 0.3);
  const double path = PathLength(truth);
  const double frozen_ate = testing::FirstPoseFrozenAte(truth);
  std::printf("scale anchor: se3 ATE %.1f mm (factor %.3f) vs %.1f mm without, path %.2f m\n",
              1000 * anchored, factor, 1000 * plain, path);
  EXPECT_EQ(no_factor, 1.0);
  EXPECT_NEAR(factor, 1.0 / 0.85, 0.03);
  const double bound = 0.01 * path;
  EXPECT_LT(anchored, bound);
  EXPECT_GT(plain, 3.0 * bound)
      << "the map kept the network's scale without the anchor: test too easy";
  EXPECT_GT(frozen_ate, 5.0 * bound) << "a frozen camera must fail the bound";
}

}  // namespace
}  // namespace dropd::slam
