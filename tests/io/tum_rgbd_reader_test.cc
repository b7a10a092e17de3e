#include "dropd/io/tum_rgbd_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "common/test_env.h"
#include "dropd/core/camera_presets.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/io/calibration_yaml.h"
#include "dropd/io/tum_trajectory_io.h"
#include "io/io_test_util.h"

namespace dropd::io {
namespace {

using dropd::testing::ErrorMessage;
using dropd::testing::WriteFile;
using ::testing::HasSubstr;

constexpr int kFrames = 6;
constexpr double kT0 = 1305031102.0;
constexpr double kDt = 1.0 / 30.0;
constexpr double kDepthLag = 0.005;  // depth stamps trail RGB by 5 ms
constexpr int kFrameWithoutDepth = 2;

double RgbTime(int i) { return kT0 + i * kDt; }
double DepthMetres(int i) { return 1.0 + 0.25 * i; }

std::string Stamp(double t) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6f", t);
  return buffer;
}

// A TUM folder written with plain OpenCV calls (independent of the io writers): RGB frame i is a
// solid colour (10 i, 0, 0), depth frame i a constant DepthMetres(i) at raw = metres * 5000, frame
// 2 has no depth, and masks mark a 2x2 square with instance id 5 in odd frames.
std::filesystem::path MakeTumFolder(const std::filesystem::path& dir, bool with_masks) {
  std::filesystem::create_directories(dir / "rgb");
  std::filesystem::create_directories(dir / "depth");
  std::filesystem::create_directories(dir / "mask");
  std::string rgb = "# color images\n# timestamp filename\n";
  std::string depth = "# depth maps\n";
  std::string mask = "# masks\n";
  std::string gt = "# timestamp tx ty tz qx qy qz qw\n";
  for (int i = 0; i < kFrames; ++i) {
    const std::string t = Stamp(RgbTime(i));
    cv::imwrite((dir / "rgb" / (t + ".png")).string(),
                cv::Mat(8, 10, CV_8UC3, cv::Scalar(10 * i, 0, 0)));
    rgb += t + " rgb/" + t + ".png\n";
    gt += t + " " + std::to_string(0.1 * i) + " 0 0 0 0 0 1\n";
    if (i != kFrameWithoutDepth) {
      const std::string td = Stamp(RgbTime(i) + kDepthLag);
      const cv::Mat raw(8, 10, CV_16UC1, cv::Scalar(std::lround(DepthMetres(i) * 5000.0)));
      cv::imwrite((dir / "depth" / (td + ".png")).string(), raw);
      depth += td + " depth/" + td + ".png\n";
    }
    cv::Mat ids(8, 10, CV_16UC1, cv::Scalar(0));
    if (i % 2 == 1) ids(cv::Rect(1, 1, 2, 2)).setTo(5);
    cv::imwrite((dir / "mask" / (t + ".png")).string(), ids);
    mask += t + " mask/" + t + ".png\n";
  }
  WriteFile(dir / "rgb.txt", rgb);
  WriteFile(dir / "depth.txt", depth);
  WriteFile(dir / "groundtruth.txt", gt);
  if (with_masks) {
    WriteFile(dir / "mask.txt", mask);
    WriteFile(dir / "instances.txt", "# instance_id coco_class_id [name]\n5 0 person\n");
  }
  return dir;
}

TEST(TumRgbdReaderTest, ReadsSyntheticFolderWithAssociatedDepth) {
  const auto dir = MakeTumFolder(dropd::testing::ScratchDir() / "my_sequence", false);
  WriteCalibrationYaml(dir / "calibration.yaml", PinholeCamera(10, 8, 9.0, 9.0, 4.5, 3.5), 5000.0,
                       30.0);
  TumRgbdReader reader(dir);
  EXPECT_EQ(reader.NumFrames(), std::optional<std::size_t>(kFrames));
  EXPECT_TRUE(reader.HasDepth());
  EXPECT_FALSE(reader.HasInstanceMasks());
  ASSERT_TRUE(reader.Camera());
  EXPECT_DOUBLE_EQ(reader.Camera()->fx(), 9.0);
  EXPECT_DOUBLE_EQ(*reader.FrameRate(), 30.0);
  EXPECT_EQ(reader.GroundTruthPath(), dir / "groundtruth.txt");
  EXPECT_EQ(ReadTumTrajectory(*reader.GroundTruthPath()).size(), static_cast<std::size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    const auto frame = reader.Next();
    ASSERT_TRUE(frame);
    ASSERT_TRUE(frame->ok()) << frame->error;
    EXPECT_EQ(frame->index, static_cast<std::size_t>(i));
    EXPECT_DOUBLE_EQ(frame->timestamp, std::stod(Stamp(RgbTime(i))));
    EXPECT_EQ(frame->image.type(), CV_8UC3);
    EXPECT_EQ(frame->image.at<cv::Vec3b>(3, 3)[0], 10 * i);
    if (i == kFrameWithoutDepth) {
      EXPECT_FALSE(frame->has_depth());
      continue;
    }
    ASSERT_TRUE(frame->has_depth());
    EXPECT_EQ(frame->depth.type(), CV_32FC1);
    EXPECT_NEAR(frame->depth.at<float>(4, 4), DepthMetres(i), 1e-6);
    // Both stamps are printed with 6 decimals, and doubles near 1.3e9 resolve 2.4e-7 s.
    EXPECT_NEAR(frame->depth_timestamp - frame->timestamp, kDepthLag, 2e-6);
  }
  EXPECT_FALSE(reader.Next());
  ASSERT_TRUE(reader.Seek(4));
  EXPECT_EQ(reader.Next()->index, 4u);
  EXPECT_FALSE(reader.Seek(kFrames));
}

TEST(TumRgbdReaderTest, DepthOffsetAndWindowFollowAssociatePy) {
  const auto dir = MakeTumFolder(dropd::testing::ScratchDir() / "seq", false);
  TumRgbdReader::Options options;
  options.max_difference = 0.004;  // the 5 ms lag no longer matches ...
  EXPECT_FALSE(TumRgbdReader(dir, options).HasDepth());
  options.offset = -kDepthLag;  // ... unless the offset removes it
  EXPECT_TRUE(TumRgbdReader(dir, options).HasDepth());
  TumRgbdReader::Options required;
  required.require_depth = true;
  TumRgbdReader only_depth(dir, required);
  EXPECT_EQ(only_depth.NumFrames(), std::optional<std::size_t>(kFrames - 1));
  TumRgbdReader::Options no_depth;
  no_depth.load_depth = false;
  TumRgbdReader rgb_only(dir, no_depth);
  EXPECT_FALSE(rgb_only.HasDepth());
  EXPECT_FALSE(rgb_only.Next()->has_depth());
  // No calibration.yaml and no freiburg in the name: the camera must come from elsewhere.
  EXPECT_FALSE(rgb_only.Camera());
}

TEST(TumRgbdReaderTest, ReadsInstanceMasksAndClasses) {
  const auto dir = MakeTumFolder(dropd::testing::ScratchDir() / "sim", true);
  TumRgbdReader reader(dir);
  EXPECT_TRUE(reader.HasInstanceMasks());
  const auto first = reader.Next();
  const auto second = reader.Next();
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->instance_mask.type(), CV_16UC1);
  EXPECT_EQ(cv::countNonZero(first->instance_mask), 0);
  EXPECT_EQ(cv::countNonZero(second->instance_mask), 4);
  EXPECT_EQ(second->instance_mask.at<std::uint16_t>(1, 1), 5);
  EXPECT_EQ(second->instance_classes, (std::map<int, int>{{5, 0}}));
}

TEST(TumRgbdReaderTest, CorruptImageIsDeliveredWithAnErrorNotThrown) {
  const auto dir = MakeTumFolder(dropd::testing::ScratchDir() / "seq", false);
  WriteFile(dir / "rgb" / (Stamp(RgbTime(1)) + ".png"), "not a png");
  std::filesystem::remove(dir / "depth" / (Stamp(RgbTime(3) + kDepthLag) + ".png"));
  TumRgbdReader reader(dir);
  EXPECT_TRUE(reader.Next()->ok());
  const auto corrupt = reader.Next();
  ASSERT_TRUE(corrupt);
  EXPECT_FALSE(corrupt->ok());
  EXPECT_THAT(corrupt->error, HasSubstr("cannot decode image"));
  reader.Next();
  const auto missing_depth = reader.Next();
  EXPECT_FALSE(missing_depth->ok());
  EXPECT_THAT(missing_depth->error, HasSubstr("image file not found"));
  EXPECT_TRUE(reader.Next()->ok());  // the sequence carries on
}

TEST(TumRgbdReaderTest, MissingFolderOrRgbListAndBadListsAreInputErrors) {
  const auto root = dropd::testing::ScratchDir();
  EXPECT_THAT(ErrorMessage<InputError>([&] { TumRgbdReader reader(root / "none"); }),
              HasSubstr("dataset folder not found"));
  std::filesystem::create_directories(root / "empty");
  EXPECT_THAT(ErrorMessage<InputError>([&] { TumRgbdReader reader(root / "empty"); }),
              HasSubstr("rgb.txt: file not found"));
  const auto dir = MakeTumFolder(root / "seq", false);
  WriteFile(dir / "depth.txt", "1.0 a.png\n0.5 b.png\n");
  EXPECT_THAT(ErrorMessage<InputError>([&] { TumRgbdReader reader(dir); }),
              HasSubstr("depth.txt:2: timestamps are not increasing"));
  TumRgbdReader::Options bad;
  bad.depth_factor = 0.0;
  EXPECT_THROW(TumRgbdReader(dir, bad), ConfigError);
}

TEST(TumRgbdReaderTest, UnknownPresetInCalibrationIsAConfigError) {
  const auto dir = MakeTumFolder(dropd::testing::ScratchDir() / "seq", false);
  WriteFile(dir / "calibration.yaml", "camera:\n  preset: kinect_v9\n");
  const std::string message = ErrorMessage<ConfigError>([&] { TumRgbdReader reader(dir); });
  EXPECT_THAT(message, HasSubstr("unknown camera preset 'kinect_v9'"));
  EXPECT_THAT(message, HasSubstr("calibration.yaml:2"));
}

TEST(TumRgbdReaderTest, RealFreiburg1XyzClip) {
  DROPD_REQUIRE_DATA(dir, kTumFr1XyzClip);
  TumRgbdReader reader(dir);
  EXPECT_EQ(reader.NumFrames(), std::optional<std::size_t>(37));
  ASSERT_TRUE(reader.Camera());
  EXPECT_EQ(reader.Camera()->ToString(), CameraPreset("tum_fr1").ToString());
  ASSERT_TRUE(reader.GroundTruthPath());
  EXPECT_EQ(ReadTumTrajectory(*reader.GroundTruthPath()).size(), 3000u);
  EXPECT_NEAR(*reader.FrameRate(), 30.0, 1.5);
  int with_depth = 0;
  Timestamp previous = 0.0;
  while (const auto frame = reader.Next()) {
    ASSERT_TRUE(frame->ok()) << frame->error;
    EXPECT_EQ(frame->image.size(), cv::Size(640, 480));
    EXPECT_GT(frame->timestamp, previous);
    previous = frame->timestamp;
    if (!frame->has_depth()) continue;
    ++with_depth;
    EXPECT_LT(std::abs(frame->depth_timestamp - frame->timestamp), 0.02);
    std::vector<float> valid;
    for (int r = 0; r < frame->depth.rows; ++r) {
      for (int c = 0; c < frame->depth.cols; ++c) {
        const float d = frame->depth.at<float>(r, c);
        if (d > 0.0f) valid.push_back(d);
      }
    }
    ASSERT_GT(valid.size(), frame->depth.total() / 2);
    std::sort(valid.begin(), valid.end());
    EXPECT_GT(valid[valid.size() / 50], 0.4f);       // 2nd percentile
    EXPECT_LT(valid[valid.size() * 49 / 50], 5.0f);  // 98th percentile
    EXPECT_GT(valid[valid.size() / 2], 0.5f);        // a desk seen from about 0.7-1 m
    EXPECT_LT(valid[valid.size() / 2], 2.0f);
  }
  // associate.py with its defaults (0.02 s) pairs 32 of the 37 RGB frames of this clip with depth
  // (computed independently with associate.py's algorithm in numpy).
  EXPECT_EQ(with_depth, 32);
}

}  // namespace
}  // namespace dropd::io
