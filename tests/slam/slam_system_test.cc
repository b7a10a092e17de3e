#include <gtest/gtest.h>

#include "dropd/slam/slam_system.h"
#include "common/trajectory_extent.h"
#include "synthetic_features.h"

namespace dropd::slam {
namespace {

using testing::PathLength;
using testing::SyntheticWorld;
using testing::SyntheticWorldOptions;

struct RunResult {
  io::Trajectory estimate;
  io::Trajectory truth;
  int lost = 0;
  std::size_t keyframes = 0;
};

RunResult RunSynthetic(const SyntheticWorldOptions& world_options, SystemOptions options,
                       int frames, const std::vector<int>& broken_frames = {}) {
  SyntheticWorld world(world_options);
  const io::Trajectory truth = SyntheticWorld::MakeTrajectory(frames, 30.0, 0.8, 0.3);
  SlamSystem system(options, world.camera(), true, testing::SyntheticVocabulary());
  RunResult run;
  for (int i = 0; i < frames; ++i) {
    frontend::FeatureFrame frame = world.Observe(i, truth[i]);
    if (std::find(broken_frames.begin(), broken_frames.end(), i) != broken_frames.end()) {
      frame = frontend::FeatureFrame{};
      frame.index = i;
      frame.timestamp = truth[i].timestamp;
      frame.error = "image failed to decode";
    }
    const auto result = system.Track(frame);
    run.lost += result.state == TrackingState::kLost;
  }
  system.Finish();
  run.estimate = system.CameraTrajectory();
  run.truth = truth;
  run.keyframes = system.NumKeyFrames();
  return run;
}

// RMS position error (ATE without alignment) after expressing the truth in the first camera's
// frame, which is the map origin.
double RmsError(const RunResult& run) {
  const Rigid3d T_cam0_world = run.truth.front().T_world_cam.Inverse();
  double sum_sq = 0.0;
  int n = 0;
  for (const auto& est : run.estimate) {
    for (const auto& gt : run.truth) {
      if (std::abs(gt.timestamp - est.timestamp) > 1e-9) continue;
      const Vec3d expected = (T_cam0_world * gt.T_world_cam).translation();
      sum_sq += (est.T_world_cam.translation() - expected).squaredNorm();
      ++n;
    }
  }
  return n > 0 ? std::sqrt(sum_sq / n) : 1e9;
}

TEST(SlamSystemTest, TracksSyntheticSequenceWithSensorDepthAccurately) {
  SyntheticWorldOptions world;
  world.depth_noise_rel = 0.005;
  const RunResult run = RunSynthetic(world, SystemOptions{}, 150);
  EXPECT_EQ(run.lost, 0);
  EXPECT_EQ(run.estimate.size(), 150u);
  EXPECT_GT(run.keyframes, 3u);
  const double length = PathLength(run.truth);
  EXPECT_LT(RmsError(run), 0.01 * length) << "path length " << length;
}

TEST(SlamSystemTest, SequentialModeIsDeterministic) {
  SyntheticWorldOptions world;
  world.depth_noise_rel = 0.01;
  world.outlier_fraction = 0.1;
  const RunResult a = RunSynthetic(world, SystemOptions{}, 60);
  const RunResult b = RunSynthetic(world, SystemOptions{}, 60);
  ASSERT_EQ(a.estimate.size(), b.estimate.size());
  for (std::size_t i = 0; i < a.estimate.size(); ++i) {
    EXPECT_EQ(a.estimate[i].timestamp, b.estimate[i].timestamp);
    EXPECT_EQ(a.estimate[i].T_world_cam.translation(), b.estimate[i].T_world_cam.translation());
    EXPECT_EQ(a.estimate[i].T_world_cam.rotation().coeffs(), b.estimate[i].T_world_cam.rotation().coeffs());
  }
}

TEST(SlamSystemTest, ThreadedModeTracksAsWell) {
  SyntheticWorldOptions world;
  world.depth_noise_rel = 0.005;
  SystemOptions options;
  options.threaded = true;
  // Also with the back-end threads at a lower priority (slam.background_niceness): they run
  // later, never fewer times, so the result must hold as well.
  for (const int niceness : {0, 10}) {
    options.background_niceness = niceness;
    const RunResult run = RunSynthetic(world, options, 120);
    EXPECT_EQ(run.lost, 0) << "niceness " << niceness;
    EXPECT_LT(RmsError(run), 0.01 * PathLength(run.truth)) << "niceness " << niceness;
  }
}

TEST(SlamSystemTest, UndecodableFramesAreLostAndTrackingContinues) {
  SyntheticWorldOptions world;
  const RunResult run = RunSynthetic(world, SystemOptions{}, 60, {20, 21, 22});
  EXPECT_EQ(run.lost, 3);
  EXPECT_EQ(run.estimate.size(), 57u);
  EXPECT_LT(RmsError(run), 0.01 * PathLength(run.truth));
}

// Kidnapped camera: after a second of frames without features the camera reappears facing a wall
// that the last reference keyframe never saw but that was mapped at the start. Tracking must come
// back within a second, through the relocaliser, into the same map and at the right pose.
TEST(SlamSystemTest, RelocalisesKidnappedCameraIntoTheSameMap) {
  constexpr int kFrames = 300;     // yawing by 2.5 pi: frame i faces 0.75 pi * i / 90
  constexpr int kLostAt = 120;     // facing the wall opposite the first one
  constexpr int kBlankFrames = 30;
  constexpr int kResumeAt = 265;   // facing the first wall again, 3/4 of a turn later
  SyntheticWorld world(SyntheticWorldOptions{});
  const io::Trajectory truth = SyntheticWorld::MakeTurn(kFrames, 30.0, 2.5 * M_PI, 0.3);
  SlamSystem system(SystemOptions{}, world.camera(), true, testing::SyntheticVocabulary());
  std::size_t index = 0;
  for (int i = 0; i < kLostAt; ++i) {
    ASSERT_NE(system.Track(world.Observe(index++, truth[i])).state, TrackingState::kLost) << i;
  }
  for (int i = 0; i < kBlankFrames; ++i) {
    frontend::FeatureFrame blank;
    blank.index = index++;
    blank.timestamp = truth[kLostAt].timestamp + (i + 1) / 30.0;
    EXPECT_EQ(system.Track(blank).state, TrackingState::kLost);
  }
  const Rigid3d T_cam0_world = truth.front().T_world_cam.Inverse();
  int recovered_after = -1;
  double worst_error = 0.0;
  for (int i = kResumeAt; i < kFrames; ++i) {
    const auto result = system.Track(world.Observe(index++, truth[i]));
    if (result.state == TrackingState::kLost) {
      EXPECT_LT(recovered_after, 0) << "lost again at frame " << i;
      continue;
    }
    if (recovered_after < 0) recovered_after = i - kResumeAt;
    ASSERT_TRUE(result.T_world_cam.has_value());
    const Vec3d expected = (T_cam0_world * truth[i].T_world_cam).translation();
    worst_error = std::max(worst_error, (result.T_world_cam->translation() - expected).norm());
  }
  system.Finish();
  ASSERT_GE(recovered_after, 0) << "never recovered";
  EXPECT_LT(recovered_after, 30);
  EXPECT_LT(worst_error, 0.03);
  EXPECT_GE(system.relocalizer()->successes(), 1);
  EXPECT_EQ(system.FramesOutsideMainMap(), 0u);
}

TEST(SlamSystemTest, OutlierKeypointsDoNotBreakTracking) {
  SyntheticWorldOptions world;
  world.outlier_fraction = 0.3;
  world.depth_noise_rel = 0.01;
  const RunResult run = RunSynthetic(world, SystemOptions{}, 90);
  EXPECT_EQ(run.lost, 0);
  EXPECT_LT(RmsError(run), 0.01 * PathLength(run.truth));
}

}  // namespace
}  // namespace dropd::slam
