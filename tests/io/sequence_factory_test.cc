#include "dropd/io/sequence_factory.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "io/io_test_util.h"

namespace dropd::io {
namespace {

using dropd::testing::ErrorMessage;
using dropd::testing::WriteFile;
using ::testing::HasSubstr;

TEST(SequenceFactoryTest, PicksTheReaderFromTheSource) {
  const auto root = dropd::testing::ScratchDir();
  const auto tum = root / "tum";
  std::filesystem::create_directories(tum / "rgb");
  cv::imwrite((tum / "rgb" / "1.0.png").string(), cv::Mat(4, 4, CV_8UC3, cv::Scalar(1)));
  WriteFile(tum / "rgb.txt", "1.0 rgb/1.0.png\n");
  EXPECT_NE(dynamic_cast<TumRgbdReader*>(OpenSequence(tum.string()).get()), nullptr);
  EXPECT_NE(dynamic_cast<ImageFolderReader*>(OpenSequence((tum / "rgb").string()).get()), nullptr);

  cv::VideoWriter writer((root / "v.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                         10.0, cv::Size(16, 16));
  for (int i = 0; i < 3; ++i) writer.write(cv::Mat(16, 16, CV_8UC3, cv::Scalar(i)));
  writer.release();
  EXPECT_NE(dynamic_cast<VideoReader*>(OpenSequence((root / "v.avi").string()).get()), nullptr);
}

TEST(SequenceFactoryTest, NothingMatchingIsAClearInputError) {
  const auto root = dropd::testing::ScratchDir();
  const std::string missing = (root / "nowhere").string();
  const std::string message = ErrorMessage<InputError>([&] { OpenSequence(missing); });
  EXPECT_THAT(message, HasSubstr(missing));
  EXPECT_THAT(message, HasSubstr("not a camera index"));
  std::filesystem::create_directories(root / "empty");
  EXPECT_THAT(ErrorMessage<InputError>([&] { OpenSequence((root / "empty").string()); }),
              HasSubstr("no rgb.txt (TUM layout) and no images"));
}

TEST(SequenceFactoryTest, ReadsDatasetOptionsFromYaml) {
  const auto yaml = YamlReader::FromString(
      "dataset:\n  max_difference: 0.01\n  offset: -0.002\n  depth_factor: 1000\n"
      "  load_depth: false\n  fps: 15\n",
      "run.yaml");
  const SequenceOptions options = ReadSequenceOptions(yaml);
  EXPECT_DOUBLE_EQ(options.tum.max_difference, 0.01);
  EXPECT_DOUBLE_EQ(options.tum.offset, -0.002);
  EXPECT_DOUBLE_EQ(options.tum.depth_factor, 1000.0);
  EXPECT_FALSE(options.tum.load_depth);
  EXPECT_DOUBLE_EQ(options.image_folder.fps, 15.0);
  EXPECT_DOUBLE_EQ(options.video.fps, 15.0);
  EXPECT_TRUE(yaml.UnusedKeys().empty());

  const auto bad = YamlReader::FromString("dataset:\n  max_difference: -1\n", "bad.yaml");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { ReadSequenceOptions(bad); }),
              HasSubstr("'dataset.max_difference': must be a positive number of seconds"));
  const auto wrong_type = YamlReader::FromString("dataset:\n  load_depth: sometimes\n", "w.yaml");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { ReadSequenceOptions(wrong_type); }),
              HasSubstr("w.yaml:2"));
}

}  // namespace
}  // namespace dropd::io
