#include <gtest/gtest.h>

#include "dropd/core/so3.h"
#include "dropd/slam/ba_residuals.h"

namespace dropd::slam {
namespace {

// Tangent-space Jacobians of a cost function: analytic (J_ambient * PlusJacobian, what Ceres uses)
// against central differences through PoseManifold::Plus for the pose and plain differences for
// the point.
void CheckJacobians(const ceres::CostFunction& cost, const double* pose, const double* point,
                    int residuals) {
  const PoseManifold manifold;
  double pose_copy[7], point_copy[3];
  std::copy(pose, pose + 7, pose_copy);
  std::copy(point, point + 3, point_copy);
  double* params[2] = {pose_copy, point_copy};
  std::vector<double> r(residuals), j_pose(residuals * 7), j_point(residuals * 3);
  double* jacobians[2] = {j_pose.data(), j_point.data()};
  ASSERT_TRUE(cost.Evaluate(params, r.data(), jacobians));
  double plus_jacobian[7 * 6];
  manifold.PlusJacobian(pose, plus_jacobian);
  constexpr double kEps = 1e-6;
  for (int k = 0; k < 6; ++k) {
    double delta[6] = {0, 0, 0, 0, 0, 0};
    std::vector<double> rp(residuals), rm(residuals);
    double moved[7];
    delta[k] = kEps;
    manifold.Plus(pose, delta, moved);
    double* plus_params[2] = {moved, point_copy};
    cost.Evaluate(plus_params, rp.data(), nullptr);
    delta[k] = -kEps;
    manifold.Plus(pose, delta, moved);
    cost.Evaluate(plus_params, rm.data(), nullptr);
    for (int i = 0; i < residuals; ++i) {
      double analytic = 0.0;
      for (int a = 0; a < 7; ++a) analytic += j_pose[i * 7 + a] * plus_jacobian[a * 6 + k];
      const double numeric = (rp[i] - rm[i]) / (2 * kEps);
      EXPECT_NEAR(numeric, analytic, 1e-5 * std::max(1.0, std::abs(analytic)))
          << "pose tangent " << k << " residual " << i;
    }
  }
  for (int k = 0; k < 3; ++k) {
    std::vector<double> rp(residuals), rm(residuals);
    point_copy[k] = point[k] + kEps;
    cost.Evaluate(params, rp.data(), nullptr);
    point_copy[k] = point[k] - kEps;
    cost.Evaluate(params, rm.data(), nullptr);
    point_copy[k] = point[k];
    for (int i = 0; i < residuals; ++i) {
      EXPECT_NEAR((rp[i] - rm[i]) / (2 * kEps), j_point[i * 3 + k], 1e-5 * std::max(1.0, std::abs(j_point[i * 3 + k])))
          << "point " << k << " residual " << i;
    }
  }
}

TEST(BaResidualsTest, ReprojectionJacobiansAndValue) {
  const Quatd q = so3::ExpQuat(Vec3d(0.1, 0.2, -0.1));
  const double pose[7] = {q.x(), q.y(), q.z(), q.w(), 0.1, -0.2, 0.3};
  const double point[3] = {0.5, -0.4, 3.0};
  const ReprojectionCost cost(Vec2d(330.0, 250.0), 1.0 / 1.2, 525.0, 520.0, 319.5, 239.5);
  CheckJacobians(cost, pose, point, 2);
  const Vec3d p = q * Vec3d(point[0], point[1], point[2]) + Vec3d(pose[4], pose[5], pose[6]);
  double r[2];
  const double* params[2] = {pose, point};
  cost.Evaluate(params, r, nullptr);
  EXPECT_NEAR(r[0], (525.0 * p.x() / p.z() + 319.5 - 330.0) / 1.2, 1e-12);
  EXPECT_NEAR(r[1], (520.0 * p.y() / p.z() + 239.5 - 250.0) / 1.2, 1e-12);
}

TEST(BaResidualsTest, ReprojectionDepthJacobiansAndValue) {
  const Quatd q = so3::ExpQuat(Vec3d(-0.3, 0.1, 0.2));
  const double pose[7] = {q.x(), q.y(), q.z(), q.w(), -0.1, 0.05, 0.2};
  const double point[3] = {0.3, 0.2, 2.0};
  const ReprojectionDepthCost cost(Vec2d(300.0, 260.0), 0.9, 1.9, 1.0 / 0.05, 525.0, 520.0, 319.5, 239.5);
  CheckJacobians(cost, pose, point, 3);
  const Vec3d p = q * Vec3d(point[0], point[1], point[2]) + Vec3d(pose[4], pose[5], pose[6]);
  double r[3];
  const double* params[2] = {pose, point};
  cost.Evaluate(params, r, nullptr);
  EXPECT_NEAR(r[0], (525.0 * p.x() / p.z() + 319.5 - 300.0) * 0.9, 1e-12);
  EXPECT_NEAR(r[1], (520.0 * p.y() / p.z() + 239.5 - 260.0) * 0.9, 1e-12);
  EXPECT_NEAR(r[2], (p.z() - 1.9) / 0.05, 1e-12);
}

TEST(BaResidualsTest, DepthPriorJacobiansAndValueMatchTheJointDepthRow) {
  const Quatd q = so3::ExpQuat(Vec3d(0.25, -0.15, 0.05));
  const double pose[7] = {q.x(), q.y(), q.z(), q.w(), 0.2, -0.1, 0.4};
  const double point[3] = {-0.4, 0.3, 2.5};
  const DepthPriorCost cost(2.7, 1.0 / 0.3);
  CheckJacobians(cost, pose, point, 1);
  // Same value as the depth row of the joint residual it replaces in the split loss.
  const ReprojectionDepthCost joint(Vec2d(300.0, 260.0), 1.0, 2.7, 1.0 / 0.3, 525.0, 520.0, 319.5, 239.5);
  double r[1], rj[3];
  const double* params[2] = {pose, point};
  cost.Evaluate(params, r, nullptr);
  joint.Evaluate(params, rj, nullptr);
  EXPECT_NEAR(r[0], rj[2], 1e-12);
  const Vec3d p = q * Vec3d(point[0], point[1], point[2]) + Vec3d(pose[4], pose[5], pose[6]);
  EXPECT_NEAR(r[0], (p.z() - 2.7) / 0.3, 1e-12);
}

TEST(BaResidualsTest, PoseManifoldIsTheLeftSe3Perturbation) {
  const PoseManifold manifold;
  const Rigid3d T(so3::ExpQuat(Vec3d(0.2, -0.1, 0.3)), Vec3d(1.0, 2.0, 3.0));
  const Quatd& q = T.rotation();
  const double x[7] = {q.x(), q.y(), q.z(), q.w(), 1.0, 2.0, 3.0};
  Vec6d delta;
  delta << 0.01, -0.02, 0.03, 0.1, 0.2, 0.3;
  double out[7];
  ASSERT_TRUE(manifold.Plus(x, delta.data(), out));
  const Rigid3d expected = Rigid3d::Exp(delta) * T;
  const Rigid3d got(Quatd(out[3], out[0], out[1], out[2]), Vec3d(out[4], out[5], out[6]));
  EXPECT_LT((got.Inverse() * expected).Log().norm(), 1e-12);
  Vec6d back;
  ASSERT_TRUE(manifold.Minus(out, x, back.data()));
  EXPECT_LT((back - delta).norm(), 1e-12);
}

TEST(BaResidualsTest, PoseGraphManifoldPlusMatchesQuaternionUpdate) {
  std::unique_ptr<ceres::Manifold> manifold(NewPoseManifold());
  const Quatd q = so3::ExpQuat(Vec3d(0.2, -0.1, 0.3));
  const double x[7] = {q.x(), q.y(), q.z(), q.w(), 1.0, 2.0, 3.0};
  const double delta[6] = {0.01, -0.02, 0.03, 0.1, 0.2, 0.3};
  double out[7];
  ASSERT_TRUE(manifold->Plus(x, delta, out));
  // Ceres' quaternion plus left-multiplies [cos|d|, sin|d| d/|d|], a rotation by 2|d|.
  const Quatd expected = so3::ExpQuat(2.0 * Vec3d(0.01, -0.02, 0.03)) * q;
  EXPECT_NEAR(Quatd(out[3], out[0], out[1], out[2]).angularDistance(expected), 0.0, 1e-12);
  EXPECT_NEAR(out[4], 1.1, 1e-12);
  EXPECT_NEAR(out[6], 3.3, 1e-12);
}

}  // namespace
}  // namespace dropd::slam
