#include <gtest/gtest.h>

#include "dropd/core/so3.h"
#include "dropd/slam/ba_residuals.h"

namespace dropd::slam {
namespace {

// Compares the cost function's Jacobians (autodiff) with central differences of its residuals, in
// the ambient 7+3 parameterisation, and checks the values themselves against a direct evaluation.
void CheckJacobians(const ceres::CostFunction& cost, double* pose, double* point, int residuals) {
  double* params[2] = {pose, point};
  std::vector<double> r(residuals);
  std::vector<double> j_pose(residuals * 7), j_point(residuals * 3);
  double* jacobians[2] = {j_pose.data(), j_point.data()};
  ASSERT_TRUE(cost.Evaluate(params, r.data(), jacobians));
  constexpr double kEps = 1e-6;
  for (int block = 0; block < 2; ++block) {
    const int size = block == 0 ? 7 : 3;
    for (int k = 0; k < size; ++k) {
      std::vector<double> rp(residuals), rm(residuals);
      const double saved = params[block][k];
      params[block][k] = saved + kEps;
      cost.Evaluate(params, rp.data(), nullptr);
      params[block][k] = saved - kEps;
      cost.Evaluate(params, rm.data(), nullptr);
      params[block][k] = saved;
      for (int i = 0; i < residuals; ++i) {
        const double numeric = (rp[i] - rm[i]) / (2 * kEps);
        const double analytic = (block == 0 ? j_pose : j_point)[i * size + k];
        EXPECT_NEAR(numeric, analytic, 1e-5 * std::max(1.0, std::abs(analytic)))
            << "block " << block << " param " << k << " residual " << i;
      }
    }
  }
}

TEST(BaResidualsTest, ReprojectionJacobiansAndValue) {
  const Quatd q = so3::ExpQuat(Vec3d(0.1, 0.2, -0.1));
  double pose[7] = {q.x(), q.y(), q.z(), q.w(), 0.1, -0.2, 0.3};
  double point[3] = {0.5, -0.4, 3.0};
  std::unique_ptr<ceres::CostFunction> cost(
      ReprojectionResidual::Create(330.0, 250.0, 1.0 / 1.2, 525.0, 520.0, 319.5, 239.5));
  CheckJacobians(*cost, pose, point, 2);
  // Value: direct projection.
  const Vec3d p = q * Vec3d(point[0], point[1], point[2]) + Vec3d(pose[4], pose[5], pose[6]);
  double r[2];
  const double* params[2] = {pose, point};
  cost->Evaluate(params, r, nullptr);
  EXPECT_NEAR(r[0], (525.0 * p.x() / p.z() + 319.5 - 330.0) / 1.2, 1e-12);
  EXPECT_NEAR(r[1], (520.0 * p.y() / p.z() + 239.5 - 250.0) / 1.2, 1e-12);
}

TEST(BaResidualsTest, DepthPriorJacobiansAndValue) {
  const Quatd q = so3::ExpQuat(Vec3d(-0.3, 0.1, 0.2));
  double pose[7] = {q.x(), q.y(), q.z(), q.w(), -0.1, 0.05, 0.2};
  double point[3] = {0.3, 0.2, 2.0};
  std::unique_ptr<ceres::CostFunction> cost(DepthPriorResidual::Create(1.9, 1.0 / 0.05));
  CheckJacobians(*cost, pose, point, 1);
  const Vec3d p = q * Vec3d(point[0], point[1], point[2]) + Vec3d(pose[4], pose[5], pose[6]);
  double r;
  const double* params[2] = {pose, point};
  cost->Evaluate(params, &r, nullptr);
  EXPECT_NEAR(r, (p.z() - 1.9) / 0.05, 1e-12);
}

TEST(BaResidualsTest, PoseManifoldPlusMatchesQuaternionUpdate) {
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
