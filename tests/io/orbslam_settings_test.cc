#include "dropd/io/orbslam_settings.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "io/io_test_util.h"

namespace dropd::io {
namespace {

using dropd::testing::ErrorMessage;
using dropd::testing::WriteFile;
using ::testing::HasSubstr;

// ORB-SLAM2-era file (as ORB-SLAM3's TUM1.yaml before v1.0): "Camera." keys, no width/height,
// top-level DepthMapFactor, plus keys DropD ignores.
constexpr const char* kOldStyle =
    "%YAML:1.0\n"
    "\n"
    "# Camera Parameters. Adjust them!\n"
    "Camera.type: \"PinHole\"\n"
    "Camera.fx: 517.306408\n"
    "Camera.fy: 516.469215\n"
    "Camera.cx: 318.643040\n"
    "Camera.cy: 255.313989\n"
    "Camera.k1: 0.262383\n"
    "Camera.k2: -0.953104\n"
    "Camera.p1: -0.005358\n"
    "Camera.p2: 0.002628\n"
    "Camera.k3: 1.163314\n"
    "Camera.fps: 30.0\n"
    "Camera.RGB: 1\n"
    "ThDepth: 40.0\n"
    "DepthMapFactor: 5000.0\n"
    "ORBextractor.nFeatures: 1000\n"
    "ORBextractor.scaleFactor: 1.2\n"
    "Viewer.KeyFrameSize: 0.05\n";

// v1.0 file: "Camera1." intrinsics, explicit size, RGBD.DepthMapFactor, an OpenCV matrix.
constexpr const char* kV1Style =
    "%YAML:1.0\n"
    "File.version: \"1.0\"\n"
    "Camera.type: \"PinHole\"\n"
    "Camera1.fx: 535.4\n"
    "Camera1.fy: 539.2\n"
    "Camera1.cx: 320.1\n"
    "Camera1.cy: 247.6\n"
    "Camera1.k1: 0.0\n"
    "Camera1.k2: 0.0\n"
    "Camera1.p1: 0.0\n"
    "Camera1.p2: 0.0\n"
    "Camera.width: 1280\n"
    "Camera.height: 720\n"
    "Camera.newWidth: 640\n"
    "Camera.fps: 15\n"
    "RGBD.DepthMapFactor: 1000.0\n"
    "ORBextractor.nFeatures: 1500\n"
    "IMU.T_b_c1: !!opencv-matrix\n"
    "   rows: 2\n"
    "   cols: 2\n"
    "   dt: f\n"
    "   data: [1.0, 0.0, 0.0, 1.0]\n";

std::filesystem::path Write(const std::string& text) {
  return WriteFile(dropd::testing::ScratchDir() / "settings.yaml", text);
}

TEST(OrbSlamSettingsTest, ReadsOldCameraStyle) {
  const OrbSlamSettings s = ReadOrbSlamSettings(Write(kOldStyle));
  EXPECT_EQ(s.camera.width(), 640);  // absent in old files
  EXPECT_EQ(s.camera.height(), 480);
  EXPECT_DOUBLE_EQ(s.camera.fx(), 517.306408);
  EXPECT_DOUBLE_EQ(s.camera.cy(), 255.313989);
  EXPECT_DOUBLE_EQ(s.camera.distortion().k2, -0.953104);
  EXPECT_DOUBLE_EQ(s.camera.distortion().k3, 1.163314);
  EXPECT_DOUBLE_EQ(s.fps, 30.0);
  EXPECT_DOUBLE_EQ(s.depth_factor, 5000.0);
  EXPECT_EQ(s.num_features, 1000);
}

TEST(OrbSlamSettingsTest, ReadsCamera1Style) {
  const OrbSlamSettings s = ReadOrbSlamSettings(Write(kV1Style));
  EXPECT_EQ(s.camera.width(), 1280);
  EXPECT_EQ(s.camera.height(), 720);
  EXPECT_DOUBLE_EQ(s.camera.fx(), 535.4);
  EXPECT_DOUBLE_EQ(s.camera.fy(), 539.2);
  EXPECT_FALSE(s.camera.HasDistortion());
  EXPECT_DOUBLE_EQ(s.fps, 15.0);
  EXPECT_DOUBLE_EQ(s.depth_factor, 1000.0);
  EXPECT_EQ(s.num_features, 1500);
}

TEST(OrbSlamSettingsTest, WrongTypeNamesKeyFileAndLine) {
  std::string text = kOldStyle;
  text.replace(text.find("Camera.fy: 516.469215"), std::string("Camera.fy: 516.469215").size(),
               "Camera.fy: [516.4]");
  const std::string message = ErrorMessage<ConfigError>([&] { ReadOrbSlamSettings(Write(text)); });
  EXPECT_THAT(message, HasSubstr("Camera.fy"));
  EXPECT_THAT(message, HasSubstr("expected a number"));
  EXPECT_THAT(message, HasSubstr("settings.yaml:6"));
  std::string features = kV1Style;
  features.replace(features.find("1500"), 4, "many");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { ReadOrbSlamSettings(Write(features)); }),
              HasSubstr("ORBextractor.nFeatures': expected an integer, got 'many' at"));
}

TEST(OrbSlamSettingsTest, RejectsOtherCameraModelsAndMissingIntrinsics) {
  std::string fisheye = kV1Style;
  fisheye.replace(fisheye.find("\"PinHole\""), 9, "\"KannalaBrandt8\"");
  const std::string message =
      ErrorMessage<ConfigError>([&] { ReadOrbSlamSettings(Write(fisheye)); });
  EXPECT_THAT(message, HasSubstr("'KannalaBrandt8' is not supported"));
  EXPECT_THAT(message, HasSubstr("settings.yaml:3"));
  EXPECT_THAT(
      ErrorMessage<ConfigError>([&] { ReadOrbSlamSettings(Write("%YAML:1.0\nCamera.fx: 1.0\n")); }),
      HasSubstr("Camera.fy"));
  std::string negative = kV1Style;
  negative.replace(negative.find("535.4"), 5, "-535.4");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { ReadOrbSlamSettings(Write(negative)); }),
              HasSubstr("'Camera1.fx': must be positive (at "));
  EXPECT_THROW(ReadOrbSlamSettings(dropd::testing::ScratchDir() / "none.yaml"), InputError);
}

TEST(OrbSlamSettingsTest, ImplausibleIntrinsicsNameTheFilesKey) {
  std::string far_cx = kV1Style;
  far_cx.replace(far_cx.find("320.1"), 5, "99999");
  const std::string cx_message =
      ErrorMessage<ConfigError>([&] { ReadOrbSlamSettings(Write(far_cx)); });
  EXPECT_THAT(cx_message, HasSubstr("'Camera1.cx': 99999 is outside the image (size 1280 px"));
  EXPECT_THAT(cx_message, HasSubstr("settings.yaml:6"));
  std::string huge_k1 = kOldStyle;
  huge_k1.replace(huge_k1.find("0.262383"), 8, "1000000");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { ReadOrbSlamSettings(Write(huge_k1)); }),
              HasSubstr("'Camera.k1': 1e+06 is implausible"));
  std::string zero_height = kV1Style;
  zero_height.replace(zero_height.find("Camera.height: 720"), 18, "Camera.height: 0");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { ReadOrbSlamSettings(Write(zero_height)); }),
              HasSubstr("'Camera.height': must be positive"));
}

}  // namespace
}  // namespace dropd::io
