#include "dropd/io/image_folder_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/io/calibration_yaml.h"
#include "io/io_test_util.h"

namespace dropd::io {
namespace {

using dropd::testing::ErrorMessage;
using ::testing::HasSubstr;

void WriteImage(const std::filesystem::path& path, int value) {
  cv::imwrite(path.string(), cv::Mat(6, 8, CV_8UC3, cv::Scalar(value, value, value)));
}

TEST(NaturalOrderTest, DigitRunsCompareAsNumbers) {
  EXPECT_TRUE(NaturalLess("frame2.png", "frame10.png"));
  EXPECT_FALSE(NaturalLess("frame10.png", "frame2.png"));
  EXPECT_TRUE(NaturalLess("a.png", "b.png"));
  EXPECT_TRUE(NaturalLess("img_9_b", "img_10_a"));
  EXPECT_TRUE(NaturalLess("frame002", "frame10"));
  EXPECT_FALSE(NaturalLess("same", "same"));
  EXPECT_NE(NaturalLess("01", "1"), NaturalLess("1", "01"));  // still a strict total order
}

TEST(ImageFolderReaderTest, NumericStemsAreTimestampsSortedByValue) {
  const auto dir = dropd::testing::ScratchDir();
  // By name "1305031102.2" sorts before ".175304"'s natural order would, so sort by value.
  WriteImage(dir / "1305031102.2.png", 2);
  WriteImage(dir / "1305031102.175304.png", 1);
  WriteImage(dir / "1305031102.25.jpg", 3);
  dropd::testing::WriteFile(dir / "notes.txt", "ignored");
  ImageFolderReader reader(dir);
  EXPECT_TRUE(reader.timestamps_from_names());
  EXPECT_EQ(reader.NumFrames(), std::optional<std::size_t>(3));
  const std::vector<double> expected = {1305031102.175304, 1305031102.2, 1305031102.25};
  for (double t : expected) {
    const auto frame = reader.Next();
    ASSERT_TRUE(frame && frame->ok());
    EXPECT_DOUBLE_EQ(frame->timestamp, t);
  }
  EXPECT_FALSE(reader.Next());
}

TEST(ImageFolderReaderTest, OtherNamesUseNaturalOrderAndFps) {
  const auto dir = dropd::testing::ScratchDir();
  WriteImage(dir / "frame10.png", 10);
  WriteImage(dir / "frame2.PNG", 2);
  WriteImage(dir / "frame1.bmp", 1);
  ImageFolderReader::Options options;
  options.fps = 20.0;
  ImageFolderReader reader(dir, options);
  EXPECT_FALSE(reader.timestamps_from_names());
  const int values[] = {1, 2, 10};
  for (int k = 0; k < 3; ++k) {
    const auto frame = reader.Next();
    ASSERT_TRUE(frame && frame->ok());
    EXPECT_DOUBLE_EQ(frame->timestamp, k / 20.0);
    EXPECT_EQ(frame->image.at<cv::Vec3b>(0, 0)[0], values[k]);
  }
  EXPECT_TRUE(reader.Seek(0));
  EXPECT_EQ(reader.Next()->image.at<cv::Vec3b>(0, 0)[0], 1);
  EXPECT_DOUBLE_EQ(*reader.FrameRate(), 20.0);
}

TEST(ImageFolderReaderTest, CalibrationCorruptImagesAndErrors) {
  const auto dir = dropd::testing::ScratchDir();
  WriteImage(dir / "a.png", 1);
  dropd::testing::WriteFile(dir / "b.png", "garbage");
  WriteCalibrationYaml(dir / "calibration.yaml", PinholeCamera(8, 6, 5, 5, 4, 3), 5000, 30);
  ImageFolderReader reader(dir);
  ASSERT_TRUE(reader.Camera());
  EXPECT_EQ(reader.Camera()->width(), 8);
  EXPECT_TRUE(reader.Next()->ok());
  const auto bad = reader.Next();
  EXPECT_FALSE(bad->ok());
  EXPECT_THAT(bad->error, HasSubstr("cannot decode image"));

  const auto empty = dropd::testing::ScratchDir() / "empty";
  std::filesystem::create_directories(empty);
  EXPECT_THAT(ErrorMessage<InputError>([&] { ImageFolderReader r(empty); }),
              HasSubstr("no images"));
  EXPECT_THROW(ImageFolderReader(empty / "missing"), InputError);
  ImageFolderReader::Options zero_fps;
  zero_fps.fps = 0.0;
  EXPECT_THROW(ImageFolderReader(dir, zero_fps), ConfigError);
}

TEST(ImageFolderReaderTest, DuplicateNumericStemsAreRejected) {
  const auto dir = dropd::testing::ScratchDir();
  WriteImage(dir / "1.5.png", 1);
  WriteImage(dir / "1.50.jpg", 2);
  EXPECT_THAT(ErrorMessage<InputError>([&] { ImageFolderReader r(dir); }),
              HasSubstr("duplicate timestamp"));
}

}  // namespace
}  // namespace dropd::io
