#include <gtest/gtest.h>

#include <random>

#include "dropd/core/errors.h"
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
  EXPECT_EQ(result.num_inliers,
            static_cast<int>(observations.size()) - flagged_true - flagged_false);
}

// A third of the matches sit on a "poster" (a landscape photo) whose predicted depth is 60 % too
// far, consistently (a shape error, not noise), the rest have network-grade depth noise. The joint
// loss must trade the poster's depth against its reprojections and drops the poster's good matches
// as outliers; the split loss keeps every match and switches only the poster's depth priors off.
TEST(PoseOptimizerTest, SplitDepthLossKeepsMatchesWhoseNetworkDepthIsWrong) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-1.5, 1.5), uz(1.5, 4.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  const Rigid3d T_true(so3::ExpQuat(Vec3d(-0.04, 0.08, 0.03)), Vec3d(-0.1, 0.05, 0.2));
  std::vector<PoseObservation> observations;
  std::vector<bool> on_poster;
  for (int i = 0; i < 300; ++i) {
    const bool poster = i % 3 == 0;
    const Vec3d p_cam = poster ? Vec3d(ux(rng) * 0.4 - 0.8, ux(rng) * 0.4, 2.0 + 0.02 * noise(rng))
                               : Vec3d(ux(rng), ux(rng) * 0.75, uz(rng));
    PoseObservation obs;
    obs.point_world = T_true.Inverse() * p_cam;
    obs.pixel = kCamera.ProjectUndistorted(p_cam) + 0.5 * Vec2d(noise(rng), noise(rng));
    obs.depth = p_cam.z() * (poster ? 1.6 : 1.0 + 0.04 * noise(rng));
    obs.inv_sigma_depth = 1.0 / (0.12 * obs.depth);
    observations.push_back(obs);
    on_poster.push_back(poster);
  }
  PoseOptimizerOptions joint_options;
  PoseOptimizerOptions split_options;
  split_options.split_depth = true;
  Vec6d offset;
  offset << 0.04, -0.03, 0.05, 0.02, -0.02, 0.01;
  const Rigid3d start = Rigid3d::Exp(offset) * T_true;
  const auto joint = PoseOptimizer(joint_options, kCamera).Optimize(start, observations);
  const auto split = PoseOptimizer(split_options, kCamera).Optimize(start, observations);
  int split_poster_depth_off = 0, split_poster_rejected = 0, joint_poster_rejected = 0;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    if (!on_poster[i]) continue;
    split_poster_depth_off += split.depth_outliers[i];
    split_poster_rejected += split.outliers[i];
    joint_poster_rejected += joint.outliers[i];
  }
  EXPECT_GE(split_poster_depth_off, 90);  // of 100: 1.2 m at 3.2 m is 3.1 sigma
  EXPECT_LE(split_poster_rejected, 10);   // reprojections kept (~5 % by the chi-square bound)
  EXPECT_GE(joint_poster_rejected, 60);   // the joint kernel throws the good matches away
  // Both poses land within about a millimetre here, where which one is closer depends on the
  // compiler's rounding (g++ release vs clang-14 ASan builds disagreed: split 1.02 mm vs joint
  // 0.87 mm under clang); what the split loss buys is the kept matches above, so the pose is only
  // required to be as good within half a millimetre.
  const double split_error = split.T_cam_world.DistanceTo(T_true);
  const double joint_error = joint.T_cam_world.DistanceTo(T_true);
  EXPECT_LT(split_error, 0.01);
  EXPECT_LE(split_error, joint_error + 5e-4) << "joint " << joint_error;
}

TEST(PoseOptimizerTest, ScaleColumnOfTheJacobianMatchesNumeric) {
  PoseOptimizerOptions options;
  options.depth_scale_log_sigma = 0.2;
  const PoseOptimizer optimizer(options, kCamera);
  const Rigid3d T(so3::ExpQuat(Vec3d(-0.1, 0.05, 0.2)), Vec3d(0.1, 0.2, -0.3));
  PoseObservation obs;
  obs.point_world = Vec3d(-0.5, 0.2, 2.5);
  obs.pixel = Vec2d(300.0, 260.0);
  obs.depth = 2.2;
  obs.inv_sigma_depth = 1.0 / 0.3;
  const double log_scale = 0.15;
  Vec3d r;
  Eigen::Matrix<double, 3, 7> J;
  optimizer.LinearizeScaled(T, std::exp(log_scale), obs, &r, &J);
  constexpr double kEps = 1e-7;
  Vec3d rp, rm;
  optimizer.LinearizeScaled(T, std::exp(log_scale + kEps), obs, &rp, nullptr);
  optimizer.LinearizeScaled(T, std::exp(log_scale - kEps), obs, &rm, nullptr);
  const Vec3d numeric = (rp - rm) / (2 * kEps);
  EXPECT_LT((numeric - J.col(6)).norm(), 1e-5 * J.col(6).norm());
  EXPECT_EQ(J(0, 6), 0.0);  // the scale moves depth rows only
  EXPECT_EQ(J(1, 6), 0.0);
  Mat36d J6;
  optimizer.Linearize(T, obs, &r, &J6);  // the 6-DoF API is the scale-1 case
  Vec3d r1;
  optimizer.LinearizeScaled(T, 1.0, obs, &r1, &J);
  EXPECT_EQ((r - r1).norm(), 0.0);
  EXPECT_EQ((J6 - J.leftCols<6>()).norm(), 0.0);
}

// Every depth of the frame is 25 % too far (a monocular network's common scale error) and
// otherwise exact. With the scale held the depth rows pull the camera back along its axis; with
// the free scale the pose comes out exact and the scale is the error's inverse.
TEST(PoseOptimizerTest, FreeDepthScaleAbsorbsACommonScaleErrorOfTheFramesDepths) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-1.5, 1.5), uz(1.0, 5.0);
  const Rigid3d T_true(so3::ExpQuat(Vec3d(0.02, -0.05, 0.04)), Vec3d(0.1, 0.05, -0.2));
  std::vector<PoseObservation> observations;
  for (int i = 0; i < 200; ++i) {
    const Vec3d p_cam(ux(rng), ux(rng) * 0.75, uz(rng));
    PoseObservation obs;
    obs.point_world = T_true.Inverse() * p_cam;
    obs.pixel = kCamera.ProjectUndistorted(p_cam);
    obs.depth = 1.25 * p_cam.z();
    obs.inv_sigma_depth = 1.0 / (0.1 * obs.depth);
    observations.push_back(obs);
  }
  Vec6d offset;
  offset << 0.03, -0.02, 0.04, 0.01, -0.01, 0.02;
  const Rigid3d start = Rigid3d::Exp(offset) * T_true;
  PoseOptimizerOptions fixed_options;
  fixed_options.rounds = 1;  // no outlier classification: the held scale must show its bias
  PoseOptimizerOptions free_options = fixed_options;
  free_options.depth_scale_log_sigma = 0.3;
  const auto fixed = PoseOptimizer(fixed_options, kCamera).Optimize(start, observations);
  const auto free = PoseOptimizer(free_options, kCamera).Optimize(start, observations);
  EXPECT_EQ(fixed.depth_scale, 1.0);
  // The prior on the log scale (0.3) against 200 depth rows at 10 %: a pull of ~1e-3 of the log.
  EXPECT_NEAR(free.depth_scale, 1.0 / 1.25, 2e-3);
  EXPECT_LT(free.T_cam_world.DistanceTo(T_true), 1e-3);
  EXPECT_GT(fixed.T_cam_world.DistanceTo(T_true), 10.0 * free.T_cam_world.DistanceTo(T_true));
  PoseOptimizerOptions bad;
  bad.depth_scale_log_sigma = -0.1;
  EXPECT_THROW(bad.Check(), ConfigError);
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
