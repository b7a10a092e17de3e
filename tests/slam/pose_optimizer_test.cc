#include <gtest/gtest.h>

#include <random>

#include "dropd/core/so3.h"
#include "dropd/slam/pose_optimizer.h"

namespace dropd::slam {
namespace {

const PinholeCamera kCamera(640, 480, 525.0, 525.0, 319.5, 239.5);

TEST(PoseOptimizerTest, AnalyticJacobianMatchesNumeric) {
  const PoseOptimizer optimizer({}, kCamera);
  const Rigid3d T(so3::ExpQuat(Vec3d(0.1, -0.2, 0.05)), Vec3d(0.3, -0.1, 0.2));
  PoseObservation obs;
  obs.point_world = Vec3d(0.4, -0.3, 3.0);
  obs.pixel = Vec2d(350.0, 200.0);
  obs.inv_sigma2_px = 1.0 / 1.44;
  obs.depth = 2.8;
  obs.inv_sigma_depth = 1.0 / 0.02;
  Vec3d r;
  Mat36d J;
  optimizer.Linearize(T, obs, &r, &J);
  constexpr double kEps = 1e-7;
  for (int k = 0; k < 6; ++k) {
    Vec6d d = Vec6d::Zero();
    d[k] = kEps;
    Vec3d rp, rm;
    optimizer.Linearize(Rigid3d::Exp(d) * T, obs, &rp, nullptr);
    optimizer.Linearize(Rigid3d::Exp(-d) * T, obs, &rm, nullptr);
    const Vec3d numeric = (rp - rm) / (2 * kEps);
    EXPECT_LT((numeric - J.col(k)).norm(), 1e-4 * std::max(1.0, J.col(k).norm())) << "column " << k;
  }
}

TEST(PoseOptimizerTest, RecoversKnownPoseWithNoiseAndOutliers) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-2.0, 2.0), uz(1.0, 6.0), upx(0, 639), upy(0, 479);
  std::normal_distribution<double> noise(0.0, 0.7);
  const Rigid3d T_true(so3::ExpQuat(Vec3d(0.05, 0.1, -0.08)), Vec3d(0.2, -0.15, 0.3));
  std::vector<PoseObservation> observations;
  std::vector<bool> is_outlier;
  for (int i = 0; i < 400; ++i) {
    const Vec3d p_cam(ux(rng), ux(rng) * 0.75, uz(rng));
    PoseObservation obs;
    obs.point_world = T_true.Inverse() * p_cam;
    obs.inv_sigma2_px = 1.0;
    const bool outlier = i % 4 == 0;  // 25% gross outliers
    obs.pixel = outlier ? Vec2d(upx(rng), upy(rng))
                        : kCamera.ProjectUndistorted(p_cam) + Vec2d(noise(rng), noise(rng));
    if (i % 2 == 0) {
      obs.depth = p_cam.z() * (1.0 + 0.002 * noise(rng));
      obs.inv_sigma_depth = 1.0 / (0.003 * p_cam.z() * p_cam.z() + 0.003);
    }
    observations.push_back(obs);
    is_outlier.push_back(outlier);
  }
  const PoseOptimizer optimizer({}, kCamera);
  // Start 10 cm and ~3 degrees away, like a poor motion-model prediction.
  Vec6d offset;
  offset << 0.06, -0.05, 0.06, 0.03, -0.03, 0.02;
  const auto result = optimizer.Optimize(Rigid3d::Exp(offset) * T_true, observations);
  EXPECT_LT(result.T_cam_world.DistanceTo(T_true), 0.01);
  EXPECT_LT(result.T_cam_world.AngleTo(T_true), 0.2 * M_PI / 180.0);
  int flagged_true = 0, flagged_false = 0;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    if (is_outlier[i] && result.outliers[i]) ++flagged_true;
    if (!is_outlier[i] && result.outliers[i]) ++flagged_false;
  }
  EXPECT_GE(flagged_true, 95);   // of 100 planted
  EXPECT_LE(flagged_false, 15);  // ~5% of 300 inliers exceed the 95% chi-square bound
  EXPECT_EQ(result.num_inliers, static_cast<int>(observations.size()) - flagged_true - flagged_false);
}

TEST(PoseOptimizerTest, OptionsCheckNamesKey) {
  PoseOptimizerOptions options;
  options.chi2_2d = -1.0;
  try {
    options.Check();
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("slam.pose_optimizer.chi2_2d"), std::string::npos);
  }
}

}  // namespace
}  // namespace dropd::slam
