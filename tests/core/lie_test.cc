#include <gtest/gtest.h>

#include <random>

#include "dropd/core/rigid3d.h"
#include "dropd/core/sim3d.h"
#include "dropd/core/so3.h"

namespace dropd {
namespace {

Vec3d RandomVec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

TEST(So3Test, ExpLogRoundTripIncludingSmallAndLargeAngles) {
  std::mt19937 rng(1);
  for (double scale : {1e-9, 1e-6, 1e-3, 0.5, 2.0, 3.0}) {
    for (int i = 0; i < 50; ++i) {
      const Vec3d phi = RandomVec(rng, scale);
      if (phi.norm() >= M_PI) continue;
      EXPECT_LT((so3::Log(so3::ExpQuat(phi)) - phi).norm(), 1e-12 + 1e-10 * phi.norm());
    }
  }
}

TEST(So3Test, ExpMatchesAngleAxis) {
  const Vec3d axis = Vec3d(1, 2, 3).normalized();
  const double angle = 0.7;
  const Mat3d expected = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  EXPECT_LT((so3::Exp(axis * angle) - expected).norm(), 1e-14);
}

TEST(So3Test, LeftJacobianMatchesNumericDerivative) {
  std::mt19937 rng(2);
  constexpr double kEps = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3d phi = RandomVec(rng, 1.5);
    Mat3d numeric;
    for (int k = 0; k < 3; ++k) {
      Vec3d d = Vec3d::Zero();
      d[k] = kEps;
      // Exp(phi + d) * Exp(phi)^-1 = Exp(J_l d)
      const Vec3d plus = so3::Log(so3::ExpQuat(phi + d) * so3::ExpQuat(phi).conjugate());
      const Vec3d minus = so3::Log(so3::ExpQuat(phi - d) * so3::ExpQuat(phi).conjugate());
      numeric.col(k) = (plus - minus) / (2 * kEps);
    }
    EXPECT_LT((numeric - so3::LeftJacobian(phi)).norm(), 1e-7);
    EXPECT_LT((so3::LeftJacobian(phi) * so3::LeftJacobianInverse(phi) - Mat3d::Identity()).norm(),
              1e-10);
    EXPECT_LT((so3::RightJacobian(phi) * so3::RightJacobianInverse(phi) - Mat3d::Identity()).norm(),
              1e-10);
  }
}

TEST(Rigid3dTest, ExpLogRoundTrip) {
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    Vec6d xi;
    xi << RandomVec(rng, 2.0), RandomVec(rng, 1.5);
    EXPECT_LT((Rigid3d::Exp(xi).Log() - xi).norm(), 1e-10);
  }
}

TEST(Rigid3dTest, CompositionInverseAndPointMapping) {
  const Rigid3d T_a_b(so3::ExpQuat(Vec3d(0.1, -0.2, 0.3)), Vec3d(1, 2, 3));
  const Rigid3d T_b_c(so3::ExpQuat(Vec3d(-0.4, 0.1, 0.2)), Vec3d(-1, 0.5, 2));
  const Vec3d p_c(0.3, -0.7, 4.0);
  EXPECT_LT(((T_a_b * T_b_c) * p_c - T_a_b * (T_b_c * p_c)).norm(), 1e-12);
  EXPECT_LT((T_a_b.Inverse() * (T_a_b * p_c) - p_c).norm(), 1e-12);
  EXPECT_LT(((T_a_b * T_a_b.Inverse()).Log()).norm(), 1e-12);
  EXPECT_LT((T_a_b.Matrix() * p_c.homogeneous() - (T_a_b * p_c).homogeneous()).norm(), 1e-12);
  EXPECT_LT((Rigid3d::FromMatrix(T_a_b.Matrix()).Log() - T_a_b.Log()).norm(), 1e-12);
}

TEST(Rigid3dTest, AdjointMovesPerturbationAcross) {
  const Rigid3d T(so3::ExpQuat(Vec3d(0.3, 0.2, -0.5)), Vec3d(0.5, -1.0, 2.0));
  Vec6d x;
  x << 0.01, -0.02, 0.03, 0.02, 0.01, -0.01;
  const Rigid3d left = Rigid3d::Exp(T.Adjoint() * x) * T;
  const Rigid3d right = T * Rigid3d::Exp(x);
  EXPECT_LT((left.Inverse() * right).Log().norm(), 1e-12);
}

TEST(Sim3dTest, InverseAndPoseTransform) {
  const Sim3d S(2.5, so3::ExpQuat(Vec3d(0.1, 0.2, 0.3)), Vec3d(1, -1, 0.5));
  const Vec3d p(0.2, 0.4, -3.0);
  EXPECT_LT((S.Inverse() * (S * p) - p).norm(), 1e-12);
  EXPECT_LT(((S * S.Inverse()).Matrix() - Mat4d::Identity()).norm(), 1e-12);
  const Rigid3d T_world_cam(so3::ExpQuat(Vec3d(0.0, 0.5, 0.0)), Vec3d(1, 2, 3));
  const Rigid3d aligned = S.TransformPose(T_world_cam);
  EXPECT_LT((aligned.translation() - S * T_world_cam.translation()).norm(), 1e-12);
  EXPECT_NEAR(aligned.AngleTo(Rigid3d(S.rotation() * T_world_cam.rotation(), Vec3d::Zero())), 0.0,
              1e-12);
}

}  // namespace
}  // namespace dropd
