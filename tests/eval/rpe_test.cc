#include "dropd/eval/rpe.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dropd/core/errors.h"
#include "dropd/core/so3.h"
#include "eval/synthetic_trajectory.h"

namespace dropd::eval {
namespace {

using dropd::testing::AddNoise;
using dropd::testing::KnownSim3;
using dropd::testing::MakeTrajectory;
using dropd::testing::Transform;

constexpr double kRate = 10.0;  // Hz

// A camera moving 10 cm per frame along its own z axis; the estimate moves 11 cm and yaws an extra
// 0.2 degrees per frame: per-frame RPE is exactly 1 cm and 0.2 deg.
void MakeDriftPair(int n, io::Trajectory* gt, io::Trajectory* est) {
  const double yaw = 0.2 * std::numbers::pi / 180.0;
  Rigid3d g, e;
  for (int i = 0; i < n; ++i) {
    gt->push_back({i / kRate, g});
    est->push_back({i / kRate, e});
    g = g * Rigid3d(Quatd::Identity(), Vec3d(0, 0, 0.10));
    e = e * Rigid3d(so3::ExpQuat(Vec3d(0, yaw, 0)), Vec3d(0, 0, 0.11));
  }
}

TEST(RpeTest, PerFrameDriftHasKnownValues) {
  io::Trajectory gt, est;
  MakeDriftPair(21, &gt, &est);
  const RpeResult r = ComputeRpe(gt, est);
  EXPECT_EQ(r.pairs, 20);
  EXPECT_NEAR(r.translation.rmse, 0.01, 1e-12);
  EXPECT_NEAR(r.translation.max, 0.01, 1e-12);
  EXPECT_NEAR(r.translation.std, 0.0, 1e-12);
  EXPECT_NEAR(r.rotation_deg.rmse, 0.2, 1e-9);
  EXPECT_NEAR(r.rotation_deg.median, 0.2, 1e-9);
  EXPECT_EQ(r.timestamps.front(), 0.0);
}

TEST(RpeTest, PerSecondPairsTheFirstPoseAtOrAfterOneSecond) {
  io::Trajectory gt, est;
  MakeDriftPair(21, &gt, &est);  // 0 .. 2 s at 10 Hz
  RpeOptions options;
  options.unit = RpeOptions::kSeconds;
  options.delta = 1.0;
  const RpeResult r = ComputeRpe(gt, est, options);
  // i = 0..10 have a partner at t_i + 1 s (10 frames later); later poses have none.
  EXPECT_EQ(r.pairs, 11);
  // Over 10 steps the extra yaw adds up to 2 deg; the translation error is that of the composed
  // relative motions, computed directly here.
  Rigid3d e;
  for (int k = 0; k < 10; ++k) e = e * est[1].T_world_cam;
  const Rigid3d expected = gt[10].T_world_cam.Inverse() * e;
  EXPECT_NEAR(r.rotation_deg.mean, 2.0, 1e-9);
  EXPECT_NEAR(r.translation.mean, expected.translation().norm(), 1e-9);

  // Irregular stamps: from t = 0 with delta 0.95 s the partner is index 10 (t = 1.04, the first
  // at or after 0.95; 10 steps, 2 deg), not the closest stamp index 9 (t = 0.9; 1.8 deg).
  io::Trajectory gt2 = gt, est2 = est;
  gt2[10].timestamp = est2[10].timestamp = 1.04;
  options.delta = 0.95;
  const RpeResult shifted = ComputeRpe(gt2, est2, options);
  ASSERT_GT(shifted.pairs, 0);
  EXPECT_EQ(shifted.timestamps.front(), 0.0);
  EXPECT_NEAR(shifted.rotation_errors_deg.front(), 2.0, 1e-9);
}

TEST(RpeTest, InvariantToAGlobalRigidTransformOfTheEstimate) {
  const auto gt = MakeTrajectory(120, 30.0);
  const auto est = AddNoise(gt, 0.01, 0.005, 3);
  const RpeResult a = ComputeRpe(gt, est);
  const RpeResult b = ComputeRpe(gt, Transform(est, KnownSim3(1.0)));
  ASSERT_EQ(a.pairs, 119);
  EXPECT_GT(a.translation.rmse, 0.005);
  EXPECT_NEAR(a.translation.rmse, b.translation.rmse, 1e-9);
  EXPECT_NEAR(a.rotation_deg.rmse, b.rotation_deg.rmse, 1e-9);
  EXPECT_NEAR(ComputeRpe(gt, gt).translation.max, 0.0, 1e-12);
}

TEST(RpeTest, TooShortGivesNoPairsAndNaN) {
  const auto gt = MakeTrajectory(10, 30.0);  // 0.3 s
  RpeOptions options;
  options.unit = RpeOptions::kSeconds;
  const RpeResult r = ComputeRpe(gt, gt, options);
  EXPECT_EQ(r.pairs, 0);
  EXPECT_TRUE(std::isnan(r.translation.rmse));
  RpeOptions fractional;
  fractional.delta = 1.5;
  EXPECT_THROW(ComputeRpe(gt, gt, fractional), ConfigError);
}

}  // namespace
}  // namespace dropd::eval
