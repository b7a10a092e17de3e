// The evaluator on the real fr1/xyz ground truth (3000 poses of a hand-held camera): the
// alignment must give back an exactly known similarity, and ATE/RPE of a trajectory with itself
// must vanish.

#include <gtest/gtest.h>

#include "common/test_env.h"
#include "dropd/core/resource_paths.h"
#include "dropd/eval/ate.h"
#include "dropd/eval/rpe.h"
#include "dropd/io/tum_trajectory_io.h"
#include "eval/synthetic_trajectory.h"

namespace dropd::eval {
namespace {

using dropd::testing::KnownSim3;
using dropd::testing::Sim3Difference;
using dropd::testing::Transform;

TEST(RealGroundTruthTest, KnownSim3OfFr1XyzIsRecovered) {
  DROPD_REQUIRE_DATA(dir, kTumFr1XyzClip);
  const io::Trajectory gt = io::ReadTumTrajectory(dir / "groundtruth.txt");
  ASSERT_EQ(gt.size(), 3000u);
  for (const double scale : {1.0, 0.31, 4.2}) {
    const Sim3d S = KnownSim3(scale);
    AteOptions options;
    options.align = scale == 1.0 ? AteOptions::kSe3 : AteOptions::kSim3;
    const AteResult r = ComputeAte(gt, Transform(gt, S), options);
    EXPECT_EQ(r.pairs, 3000);
    EXPECT_LT(Sim3Difference(r.alignment, S.Inverse()), 1e-9) << "scale " << scale;
    EXPECT_NEAR(r.scale, 1.0 / scale, 1e-9);
    EXPECT_LT(r.rmse, 1e-9);
  }
}

TEST(RealGroundTruthTest, RpeOfFr1XyzWithItselfIsZeroAndDriftIsMeasured) {
  DROPD_REQUIRE_DATA(dir, kTumFr1XyzClip);
  const io::Trajectory gt = io::ReadTumTrajectory(dir / "groundtruth.txt");
  RpeOptions per_second;
  per_second.unit = RpeOptions::kSeconds;
  const RpeResult same = ComputeRpe(gt, gt, per_second);
  EXPECT_GT(same.pairs, 2500);  // 30 s at 100 Hz, minus the last second
  EXPECT_LT(same.translation.max, 1e-12);
  EXPECT_LT(same.rotation_deg.max, 1e-6);
  // Every relative motion of the estimate scaled by 1.1: per-frame error = 10 % of each step.
  const io::Trajectory scaled = Transform(gt, Sim3d(1.1, Quatd::Identity(), Vec3d::Zero()));
  const RpeResult drift = ComputeRpe(gt, scaled);
  double expected_sq = 0.0;
  for (std::size_t i = 0; i + 1 < gt.size(); ++i) {
    const double step = (gt[i].T_world_cam.Inverse() * gt[i + 1].T_world_cam).translation().norm();
    expected_sq += 0.01 * step * step;
  }
  EXPECT_NEAR(drift.translation.rmse, std::sqrt(expected_sq / (gt.size() - 1)), 1e-12);
  EXPECT_LT(drift.rotation_deg.max, 1e-6);
}

}  // namespace
}  // namespace dropd::eval
