// Camera motion generators: conventions, bounds, smoothness, loop revisit and trajectory replay.

#include <gtest/gtest.h>

#include <cmath>

#include "dropd/core/errors.h"
#include "dropd/sim/camera_motion.h"
#include "dropd/sim/handheld_motion.h"
#include "dropd/sim/loop_motion.h"
#include "dropd/sim/rotation_motion.h"
#include "dropd/sim/trajectory_motion.h"

namespace dropd::sim {
namespace {

TEST(LookAtTest, OpticalAxisPointsAtTargetAndImageDownIsWorldDown) {
  const Vec3d eye(1, 2, 1.5);
  const Vec3d target(4, 2, 1.5);
  const Rigid3d T = LookAt(eye, target);
  EXPECT_TRUE(T.translation().isApprox(eye));
  const Mat3d R = T.RotationMatrix();
  EXPECT_TRUE(R.col(2).isApprox(Vec3d::UnitX()));   // z forward
  EXPECT_TRUE(R.col(1).isApprox(-Vec3d::UnitZ()));  // y down
  EXPECT_TRUE(R.col(0).isApprox(-Vec3d::UnitY()));  // x right (looking along +x, right is -y)
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_THROW(LookAt(eye, eye), ConfigError);
  EXPECT_THROW(LookAt(eye, eye + Vec3d::UnitZ()), ConfigError);
}

TEST(HandheldMotionTest, StaysInsideItsBoxAndIsSmooth) {
  HandheldMotion::Options o;
  HandheldMotion motion(o, 11);
  const Vec3d bound = o.eye_amplitude + Vec3d::Constant(o.tremor_amplitude);
  const double dt = 1.0 / 30.0;
  double max_step = 0.0;
  double max_angle = 0.0;
  for (int i = 0; i < 3000; ++i) {
    const Rigid3d a = motion.PoseAt(i * dt);
    const Rigid3d b = motion.PoseAt((i + 1) * dt);
    const Vec3d offset = a.translation() - o.eye;
    EXPECT_TRUE((offset.cwiseAbs().array() <= bound.array() + 1e-12).all()) << i;
    max_step = std::max(max_step, a.DistanceTo(b));
    max_angle = std::max(max_angle, a.AngleTo(b));
  }
  // Hand-held: well below 1 m/s and 60 deg/s at 30 Hz.
  EXPECT_LT(max_step, 1.0 * dt);
  EXPECT_LT(max_angle, 1.05 * dt);
  EXPECT_GT(max_step, 0.0);
}

TEST(HandheldMotionTest, SeedChangesTheMotionDeterministically) {
  HandheldMotion a(HandheldMotion::Options{}, 1), b(HandheldMotion::Options{}, 1);
  HandheldMotion c(HandheldMotion::Options{}, 2);
  EXPECT_TRUE(a.PoseAt(3.3).Matrix().isApprox(b.PoseAt(3.3).Matrix(), 0.0));
  EXPECT_GT(a.PoseAt(3.3).DistanceTo(c.PoseAt(3.3)), 1e-3);
}

TEST(RotationMotionTest, CentreNeverMoves) {
  RotationMotion::Options o;
  RotationMotion motion(o, 5);
  double max_angle = 0.0;
  for (int i = 0; i < 300; ++i) {
    const Rigid3d pose = motion.PoseAt(i / 30.0);
    EXPECT_TRUE(pose.translation().isApprox(o.eye, 1e-12));
    max_angle = std::max(max_angle, pose.AngleTo(motion.PoseAt(0.0)));
  }
  EXPECT_GT(max_angle, 0.2);  // it does rotate
}

TEST(LoopMotionTest, LeavesTheStartAndComesBack) {
  LoopMotion::Options o;
  LoopMotion motion(o, 9);
  const Rigid3d start = motion.PoseAt(0.0);
  const Rigid3d half = motion.PoseAt(0.5 * o.period);
  const Rigid3d back = motion.PoseAt(o.period);
  EXPECT_GT(start.DistanceTo(half), 2.0 * std::min(o.radii.x(), o.radii.y()) - 0.2);
  // Back within the wobble bounds (eye and look-at each move at most wobble_amplitude per axis).
  EXPECT_LT(start.DistanceTo(back), 2.0 * std::sqrt(3.0) * o.wobble_amplitude);
  EXPECT_LT(start.AngleTo(back), 0.1);
}

io::Trajectory MakeTrajectory() {
  io::Trajectory t;
  for (int i = 0; i <= 10; ++i) {
    const double s = i * 0.1;
    t.push_back({100.0 + s, Rigid3d(Quatd(Eigen::AngleAxisd(0.3 * s, Vec3d::UnitY())),
                                    Vec3d(s, 0.5 * s, 2.0))});
  }
  return t;
}

TEST(TrajectoryMotionTest, ReplaysRelativeMotionFromTheAnchor) {
  const io::Trajectory recorded = MakeTrajectory();
  const Rigid3d anchor = LookAt(Vec3d(-1, 0, 1.4), Vec3d(2, 0, 1));
  TrajectoryMotion motion(recorded, anchor, "test");
  EXPECT_NEAR(motion.Duration(), 1.0, 1e-12);
  EXPECT_TRUE(motion.PoseAt(0.0).Matrix().isApprox(anchor.Matrix(), 1e-12));
  for (int i = 0; i <= 10; ++i) {
    const Rigid3d expected_rel = recorded[0].T_world_cam.Inverse() * recorded[i].T_world_cam;
    const Rigid3d rel = anchor.Inverse() * motion.PoseAt(i * 0.1);
    EXPECT_LT(rel.DistanceTo(expected_rel), 1e-9);
    EXPECT_LT(rel.AngleTo(expected_rel), 1e-9);
  }
  // Midway between samples: linear translation, slerped rotation.
  const Rigid3d mid = anchor.Inverse() * motion.PoseAt(0.05);
  const Rigid3d a = recorded[0].T_world_cam.Inverse() * recorded[0].T_world_cam;
  const Rigid3d b = recorded[0].T_world_cam.Inverse() * recorded[1].T_world_cam;
  EXPECT_LT((mid.translation() - 0.5 * (a.translation() + b.translation())).norm(), 1e-3);
}

TEST(TrajectoryMotionTest, RejectsTooShortOrUnorderedInput) {
  io::Trajectory one = {{0.0, Rigid3d()}};
  EXPECT_THROW(TrajectoryMotion(one, Rigid3d(), "x"), InputError);
  io::Trajectory unordered = {{1.0, Rigid3d()}, {0.5, Rigid3d()}};
  EXPECT_THROW(TrajectoryMotion(unordered, Rigid3d(), "x"), InputError);
}

}  // namespace
}  // namespace dropd::sim
