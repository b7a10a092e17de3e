#include "dropd/io/depth_image.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/io/instance_mask_io.h"
#include "io/io_test_util.h"

namespace dropd::io {
namespace {

using dropd::testing::ErrorMessage;
using ::testing::HasSubstr;

TEST(DepthImageTest, EncodeDecodeRoundTripsToHalfARawUnit) {
  const auto dir = dropd::testing::ScratchDir();
  cv::Mat depth(4, 5, CV_32FC1);
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c)
      depth.at<float>(r, c) = 0.4f + 0.37f * static_cast<float>(r * 5 + c);
  }
  depth.at<float>(0, 0) = 0.0f;                                     // invalid stays invalid
  depth.at<float>(0, 1) = std::numeric_limits<float>::quiet_NaN();  // not finite -> invalid
  depth.at<float>(0, 2) = -1.0f;                                    // negative -> invalid
  depth.at<float>(0, 3) = 20.0f;                                    // beyond 65535/5000 m
  WriteDepthPng(dir / "d.png", depth, 5000.0);
  const cv::Mat raw = cv::imread((dir / "d.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  EXPECT_EQ(raw.at<std::uint16_t>(1, 0),
            static_cast<std::uint16_t>(std::lround((0.4 + 0.37f * 5) * 5000)));
  const cv::Mat read = ReadDepthPng(dir / "d.png", 5000.0);
  ASSERT_EQ(read.type(), CV_32FC1);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(read.at<float>(0, c), 0.0f) << c;
  for (int r = 1; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) {
      EXPECT_NEAR(read.at<float>(r, c), depth.at<float>(r, c), 0.5 / 5000.0 + 1e-6);
    }
  }
}

TEST(DepthImageTest, DepthFactorScalesValues) {
  cv::Mat raw(1, 1, CV_16UC1, cv::Scalar(5000));
  EXPECT_FLOAT_EQ(DecodeDepth(raw, 5000.0).at<float>(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(DecodeDepth(raw, 1000.0).at<float>(0, 0), 5.0f);
  EXPECT_THROW(DecodeDepth(raw, 0.0), ConfigError);
}

TEST(DepthImageTest, MissingCorruptAndWrongTypeFilesAreInputErrors) {
  const auto dir = dropd::testing::ScratchDir();
  EXPECT_THAT(ErrorMessage<InputError>([&] { ReadDepthPng(dir / "none.png"); }),
              HasSubstr("none.png: image file not found"));
  dropd::testing::WriteFile(dir / "corrupt.png", "\x89PNG this is not really a png");
  EXPECT_THAT(ErrorMessage<InputError>([&] { ReadDepthPng(dir / "corrupt.png"); }),
              HasSubstr("corrupt.png: cannot decode image"));
  cv::imwrite((dir / "rgb.png").string(), cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_THAT(ErrorMessage<InputError>([&] { ReadDepthPng(dir / "rgb.png"); }),
              HasSubstr("expected a 16-bit single-channel depth image, found CV_8UC3"));
}

TEST(InstanceMaskIoTest, MaskAndTableRoundTrip) {
  const auto dir = dropd::testing::ScratchDir();
  cv::Mat ids(3, 3, CV_16UC1, cv::Scalar(0));
  ids.at<std::uint16_t>(1, 1) = 7;
  ids.at<std::uint16_t>(2, 0) = 300;
  WriteInstanceMaskPng(dir / "m.png", ids);
  const cv::Mat read = ReadInstanceMaskPng(dir / "m.png");
  EXPECT_EQ(cv::countNonZero(read != ids), 0);
  WriteInstanceTable(dir / "instances.txt", {{7, {0, "person"}}, {300, {2, ""}}});
  const auto table = ReadInstanceTable(dir / "instances.txt");
  ASSERT_EQ(table.size(), 2u);
  EXPECT_EQ(table.at(7).class_id, 0);
  EXPECT_EQ(table.at(7).name, "person");
  EXPECT_EQ(InstanceClasses(table), (std::map<int, int>{{7, 0}, {300, 2}}));
}

TEST(InstanceMaskIoTest, BadTablesNameFileAndLine) {
  const auto dir = dropd::testing::ScratchDir();
  const auto read = [&](const std::string& text) {
    const auto path = dropd::testing::WriteFile(dir / "instances.txt", text);
    return ErrorMessage<InputError>([&] { ReadInstanceTable(path); });
  };
  EXPECT_THAT(read("# id class\n1 0 person\n1 2\n"),
              HasSubstr("instances.txt:3: duplicate instance id 1 (also on line 2)"));
  EXPECT_THAT(read("0 1\n"), HasSubstr("instances.txt:1: instance id 0 outside 1..65535"));
  EXPECT_THAT(read("1 x\n"), HasSubstr("instances.txt:1: class id 'x' is not an integer"));
  EXPECT_THAT(read("1\n"), HasSubstr("instances.txt:1: expected 'instance_id coco_class_id"));
}

}  // namespace
}  // namespace dropd::io
