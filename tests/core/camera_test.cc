#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <random>

#include "dropd/core/camera_presets.h"
#include "dropd/core/errors.h"
#include "dropd/core/pinhole_camera.h"

namespace dropd {
namespace {

TEST(PinholeCameraTest, ProjectBackprojectRoundTripWithDistortion) {
  const PinholeCamera camera = CameraPreset("tum_fr1");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 639.0);
  std::uniform_real_distribution<double> v(0.0, 479.0);
  std::uniform_real_distribution<double> z(0.3, 8.0);
  for (int i = 0; i < 500; ++i) {
    const Vec2d raw(u(rng), v(rng));
    const double depth = z(rng);
    const Vec3d p = camera.Backproject(raw, depth);
    EXPECT_NEAR(p.z(), depth, 1e-12);
    const auto projected = camera.Project(p);
    ASSERT_TRUE(projected.has_value());
    EXPECT_LT((*projected - raw).norm(), 1e-9) << "at " << raw.transpose();
  }
}

TEST(PinholeCameraTest, UndistortionAgreesWithOpenCv) {
  const PinholeCamera camera = CameraPreset("tum_fr1");
  std::vector<cv::Point2d> raw = {{10.5, 12.25}, {320, 240}, {630, 470}, {100, 400}, {600, 30}};
  std::vector<cv::Point2d> ocv;
  // OpenCV's iterative undistortion converges loosely by default; ask for many iterations.
  cv::undistortPoints(raw, ocv, camera.K(), camera.DistortionCoefficients(), cv::noArray(),
                      camera.K(), cv::TermCriteria(cv::TermCriteria::COUNT, 200, 0));
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const Vec2d ours = camera.UndistortPixel({raw[i].x, raw[i].y});
    EXPECT_NEAR(ours.x(), ocv[i].x, 1e-3);
    EXPECT_NEAR(ours.y(), ocv[i].y, 1e-3);
    const Vec2d back = camera.DistortPixel(ours);
    EXPECT_NEAR(back.x(), raw[i].x, 1e-9);
    EXPECT_NEAR(back.y(), raw[i].y, 1e-9);
  }
}

TEST(PinholeCameraTest, ProjectionJacobianMatchesNumeric) {
  const PinholeCamera camera = CameraPreset("tum_fr3");
  const Vec3d p(0.4, -0.3, 2.1);
  const Mat23d analytic = camera.ProjectionJacobian(p);
  constexpr double kEps = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Vec3d d = Vec3d::Zero();
    d[k] = kEps;
    const Vec2d numeric =
        (camera.ProjectUndistorted(p + d) - camera.ProjectUndistorted(p - d)) / (2 * kEps);
    EXPECT_LT((numeric - analytic.col(k)).norm(), 1e-6);
  }
}

TEST(PinholeCameraTest, PointsBehindTheCameraDoNotProject) {
  const PinholeCamera camera = CameraPreset("tum_fr3");
  EXPECT_FALSE(camera.Project(Vec3d(0, 0, -1)).has_value());
  EXPECT_FALSE(camera.Project(Vec3d(0, 0, 0)).has_value());
}

TEST(PinholeCameraTest, ScaledCameraProjectsToScaledPixels) {
  const PinholeCamera camera = CameraPreset("tum_fr3");
  const PinholeCamera half = camera.Scaled(0.5);
  EXPECT_EQ(half.width(), 320);
  EXPECT_EQ(half.height(), 240);
  const Vec3d p(0.2, 0.1, 1.5);
  const Vec2d full_px = camera.ProjectUndistorted(p);
  const Vec2d half_px = half.ProjectUndistorted(p);
  EXPECT_NEAR(half_px.x(), (full_px.x() + 0.5) * 0.5 - 0.5, 1e-12);
  EXPECT_NEAR(half_px.y(), (full_px.y() + 0.5) * 0.5 - 0.5, 1e-12);
}

TEST(CameraPresetTest, KnownPresetsAndGuessing) {
  const PinholeCamera fr1 = CameraPreset("tum_fr1");
  EXPECT_DOUBLE_EQ(fr1.fx(), 517.306408);
  EXPECT_DOUBLE_EQ(fr1.distortion().k3, 1.163314);
  EXPECT_DOUBLE_EQ(CameraPreset("tum_fr2").cx(), 325.141442);
  EXPECT_FALSE(CameraPreset("tum_fr3").HasDistortion());
  EXPECT_EQ(GuessTumPreset("rgbd_dataset_freiburg1_xyz"), "tum_fr1");
  EXPECT_EQ(GuessTumPreset("rgbd_dataset_freiburg3_walking_xyz"), "tum_fr3");
  EXPECT_EQ(GuessTumPreset("my_video"), "");
}

TEST(CameraPresetTest, UnknownPresetNamesTheKnownOnes) {
  try {
    CameraPreset("kinect_v9");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("kinect_v9"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("tum_fr1"), std::string::npos);
  }
}

TEST(PinholeCameraTest, CheckRejectsBadValues) {
  EXPECT_THROW(PinholeCamera(640, 480, -1, 500, 320, 240).Check(), ConfigError);
  EXPECT_THROW(PinholeCamera(0, 480, 500, 500, 320, 240).Check(), ConfigError);
  EXPECT_THROW(PinholeCamera(640, 480, 500, 500, NAN, 240).Check(), ConfigError);
  EXPECT_NO_THROW(CameraPreset("tum_fr1").Check());
}

// The key a ConfigError names, or "<no exception>".
std::string RejectedKey(const PinholeCamera& camera) {
  try {
    camera.Check();
  } catch (const ConfigError& e) {
    return e.key();
  }
  return "<no exception>";
}

TEST(PinholeCameraTest, CheckRejectsImplausibleIntrinsics) {
  EXPECT_EQ(RejectedKey(PinholeCamera(640, 480, 500, 500, 99999, 240)), "camera.cx");
  EXPECT_EQ(RejectedKey(PinholeCamera(640, 480, 500, 500, 320, -1e4)), "camera.cy");
  EXPECT_EQ(RejectedKey(PinholeCamera(640, 480, 500, INFINITY, 320, 240)), "camera.fy");
  EXPECT_EQ(RejectedKey(PinholeCamera(640, -480, 500, 500, 320, 240)), "camera.height");
  EXPECT_EQ(RejectedKey(PinholeCamera(640, 480, 500, 500, 320, 240, {1e6, 0, 0, 0, 0})),
            "camera.k1");
  EXPECT_EQ(RejectedKey(PinholeCamera(640, 480, 500, 500, 320, 240, {0, 0, 0, -11, 0})),
            "camera.p2");
  EXPECT_EQ(RejectedKey(PinholeCamera(640, 480, 500, 500, 320, 240, {0, 0, 0, 0, NAN})),
            "camera.k3");
  try {
    PinholeCamera(640, 480, 500, 500, 99999, 240).Check();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("99999 is outside the image (size 640 px"),
              std::string::npos)
        << e.what();
  }
}

TEST(PinholeCameraTest, CheckAcceptsValuesAtTheBounds) {
  // The margin is a quarter of the image: -160..800 for cx and -120..600 for cy at 640x480.
  const double k = PinholeCamera::kMaxDistortionCoefficient;
  EXPECT_EQ(RejectedKey(PinholeCamera(640, 480, 500, 500, -160, 600, {k, -k, k, -k, k})),
            "<no exception>");
  EXPECT_EQ(RejectedKey(PinholeCamera(640, 480, 500, 500, 800, -120)), "<no exception>");
  EXPECT_EQ(RejectedKey(PinholeCamera(640, 480, 500, 500, 800.5, 240)), "camera.cx");
  EXPECT_EQ(RejectedKey(PinholeCamera(640, 480, 500, 500, 320, -120.5)), "camera.cy");
  EXPECT_EQ(RejectedKey(PinholeCamera(640, 480, 500, 500, 320, 240, {0, 0, 0, 0, k * 1.01})),
            "camera.k3");
  for (const char* preset : {"tum_fr1", "tum_fr2", "tum_fr3", "tum_ros_default"}) {
    EXPECT_EQ(RejectedKey(CameraPreset(preset)), "<no exception>") << preset;
  }
}

}  // namespace
}  // namespace dropd
