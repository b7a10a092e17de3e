#include "dropd/io/calibration_yaml.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/test_env.h"
#include "dropd/core/camera_presets.h"
#include "dropd/core/errors.h"
#include "dropd/core/yaml_reader.h"
#include "dropd/io/camera_config.h"
#include "io/io_test_util.h"

namespace dropd::io {
namespace {

using dropd::testing::ErrorMessage;
using dropd::testing::WriteFile;
using ::testing::HasSubstr;

// The example of docs/configuration.md, verbatim.
constexpr const char* kDocumentedExample =
    "camera:\n"
    "  width: 640\n"
    "  height: 480\n"
    "  fx: 525.0\n"
    "  fy: 525.0\n"
    "  cx: 319.5\n"
    "  cy: 239.5\n"
    "  k1: 0.0   # k2, p1, p2, k3 likewise, optional, default 0\n"
    "depth_factor: 5000\n"
    "fps: 30\n";

std::string ConfigErrorOf(const std::string& text) {
  const auto path = WriteFile(dropd::testing::ScratchDir() / "calibration.yaml", text);
  return ErrorMessage<ConfigError>([&] { ReadCalibrationYaml(path); });
}

TEST(CalibrationYamlTest, ReadsTheDocumentedFormat) {
  const auto path =
      WriteFile(dropd::testing::ScratchDir() / "calibration.yaml", kDocumentedExample);
  double depth_factor = 0.0;
  double fps = 0.0;
  const PinholeCamera camera = ReadCalibrationYaml(path, &depth_factor, &fps);
  EXPECT_EQ(camera.width(), 640);
  EXPECT_EQ(camera.height(), 480);
  EXPECT_DOUBLE_EQ(camera.fx(), 525.0);
  EXPECT_DOUBLE_EQ(camera.cy(), 239.5);
  EXPECT_FALSE(camera.HasDistortion());
  EXPECT_DOUBLE_EQ(depth_factor, 5000.0);
  EXPECT_DOUBLE_EQ(fps, 30.0);
}

TEST(CalibrationYamlTest, WriterRoundTripsEveryField) {
  const auto dir = dropd::testing::ScratchDir();
  const PinholeCamera fr1 = CameraPreset("tum_fr1");
  WriteCalibrationYaml(dir / "calibration.yaml", fr1, 1000.0, 15.0);
  double depth_factor = 0.0;
  double fps = 0.0;
  const PinholeCamera read = ReadCalibrationYaml(dir / "calibration.yaml", &depth_factor, &fps);
  EXPECT_EQ(read.ToString(), fr1.ToString());
  EXPECT_EQ(read.fx(), fr1.fx());
  EXPECT_EQ(read.distortion().k3, fr1.distortion().k3);
  EXPECT_EQ(depth_factor, 1000.0);
  EXPECT_EQ(fps, 15.0);
}

TEST(CalibrationYamlTest, OptionalKeysLeaveDefaults) {
  const auto path =
      WriteFile(dropd::testing::ScratchDir() / "calibration.yaml", "camera: {preset: tum_fr3}\n");
  double depth_factor = 5000.0;
  const PinholeCamera camera = ReadCalibrationYaml(path, &depth_factor, nullptr);
  EXPECT_DOUBLE_EQ(camera.fx(), 535.4);
  EXPECT_DOUBLE_EQ(depth_factor, 5000.0);
}

TEST(CalibrationYamlTest, UnknownPresetNamesKeyFileAndLine) {
  const std::string message = ConfigErrorOf("# my camera\ncamera:\n  preset: tum_fr9\n");
  EXPECT_THAT(message, HasSubstr("camera.preset"));
  EXPECT_THAT(message, HasSubstr("unknown camera preset 'tum_fr9'"));
  EXPECT_THAT(message, HasSubstr("calibration.yaml:3"));
}

TEST(CalibrationYamlTest, WrongTypeNamesKeyFileAndLine) {
  const std::string message = ConfigErrorOf(
      "camera:\n  width: 640\n  height: 480\n  fx: fast\n  fy: 1\n  cx: 1\n  cy: 1\n");
  EXPECT_THAT(message, HasSubstr("camera.fx"));
  EXPECT_THAT(message, HasSubstr("expected a number, got 'fast'"));
  EXPECT_THAT(message, HasSubstr("calibration.yaml:4"));
}

TEST(CalibrationYamlTest, InvalidValuesUnknownKeysAndMissingCamera) {
  EXPECT_THAT(ConfigErrorOf("camera:\n  width: 640\n  height: 480\n  fx: -5\n  fy: 1\n  cx: 1\n"
                            "  cy: 1\n"),
              HasSubstr("camera.fx': must be positive (at "));
  EXPECT_THAT(ConfigErrorOf(std::string(kDocumentedExample) + "fsp: 30\n"),
              HasSubstr("'fsp': unknown key"));
  EXPECT_THAT(ConfigErrorOf("fps: 30\n"), HasSubstr("'camera': missing"));
  EXPECT_THAT(ConfigErrorOf("camera:\n  width: 640\n  fx: 5\n"), HasSubstr("camera.height"));
  EXPECT_THAT(ConfigErrorOf("camera:\n  preset: tum_fr1\n  fx: 5\n"), HasSubstr("exactly one of"));
  std::string negative_factor = kDocumentedExample;
  negative_factor.replace(negative_factor.find("depth_factor: 5000"), 18, "depth_factor: -1");
  EXPECT_THAT(ConfigErrorOf(negative_factor), HasSubstr("'depth_factor': must be positive (at "));
}

TEST(CalibrationYamlTest, ImplausibleIntrinsicsNameKeyFileAndLine) {
  std::string far_cx = kDocumentedExample;
  far_cx.replace(far_cx.find("cx: 319.5"), 9, "cx: 99999");
  const std::string cx_message = ConfigErrorOf(far_cx);
  EXPECT_THAT(cx_message, HasSubstr("'camera.cx': 99999 is outside the image"));
  EXPECT_THAT(cx_message, HasSubstr("calibration.yaml:6"));
  std::string huge_k1 = kDocumentedExample;
  huge_k1.replace(huge_k1.find("k1: 0.0"), 7, "k1: 1e6");
  const std::string k1_message = ConfigErrorOf(huge_k1);
  EXPECT_THAT(k1_message, HasSubstr("'camera.k1': 1e+06 is implausible"));
  EXPECT_THAT(k1_message, HasSubstr("calibration.yaml:8"));
  // A block under another prefix reports its own key.
  const std::string nested = ErrorMessage<ConfigError>([] {
    ReadCameraBlock(YamlReader::FromString("rig:\n  cam: {width: 64, height: 48, fx: 50, fy: 50, "
                                           "cx: 32, cy: 24, k2: -20}\n",
                                           "rig.yaml"),
                    "rig.cam");
  });
  EXPECT_THAT(nested, HasSubstr("'rig.cam.k2': -20 is implausible"));
}

TEST(CalibrationYamlTest, MissingFileAndInvalidYamlAreInputErrors) {
  const auto dir = dropd::testing::ScratchDir();
  EXPECT_THROW(ReadCalibrationYaml(dir / "none.yaml"), InputError);
  const auto bad = WriteFile(dir / "bad.yaml", "camera:\n  fx: [1, 2\n");
  EXPECT_THAT(ErrorMessage<InputError>([&] { ReadCalibrationYaml(bad); }), HasSubstr("bad.yaml:"));
}

TEST(CameraBlockTest, PresetSettingsAndExplicitStyles) {
  const auto dir = dropd::testing::ScratchDir();
  WriteFile(dir / "orb.yaml",
            "%YAML:1.0\nCamera1.fx: 600.0\nCamera1.fy: 601.0\nCamera1.cx: 320.0\n"
            "Camera1.cy: 240.0\nCamera.width: 640\nCamera.height: 480\n");
  const auto config = WriteFile(dir / "run.yaml", "camera:\n  settings: orb.yaml\n");
  const auto camera = ReadCameraBlock(YamlReader::FromFile(config.string()), "camera");
  ASSERT_TRUE(camera);
  EXPECT_DOUBLE_EQ(camera->fy(), 601.0);
  const auto none = ReadCameraBlock(YamlReader::FromString("other: 1\n", "x.yaml"), "camera");
  EXPECT_FALSE(none);
  const auto nested = ReadCameraBlock(
      YamlReader::FromString("sensor:\n  cam:\n    preset: tum_fr2\n", "y.yaml"), "sensor.cam");
  ASSERT_TRUE(nested);
  EXPECT_DOUBLE_EQ(nested->fx(), 520.908620);
}

}  // namespace
}  // namespace dropd::io
