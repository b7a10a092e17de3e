#include "dropd/io/video_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "io/io_test_util.h"

namespace dropd::io {
namespace {

using dropd::testing::ErrorMessage;
using ::testing::HasSubstr;

constexpr int kFrames = 12;
constexpr double kFps = 25.0;

// Motion-JPEG in AVI is written by OpenCV's built-in encoder, so no codec library is needed.
std::filesystem::path WriteVideo(const std::filesystem::path& path) {
  cv::VideoWriter writer(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), kFps,
                         cv::Size(64, 48));
  EXPECT_TRUE(writer.isOpened());
  for (int i = 0; i < kFrames; ++i)
    writer.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(20 * i, 50, 200)));
  writer.release();
  return path;
}

TEST(VideoReaderTest, ReadsFramesWithIncreasingTimestamps) {
  const auto path = WriteVideo(dropd::testing::ScratchDir() / "clip.avi");
  VideoReader reader(path);
  EXPECT_FALSE(reader.is_camera());
  EXPECT_EQ(reader.NumFrames(), std::optional<std::size_t>(kFrames));
  EXPECT_DOUBLE_EQ(*reader.FrameRate(), kFps);
  std::vector<Timestamp> times;
  while (const auto frame = reader.Next()) {
    ASSERT_TRUE(frame->ok());
    EXPECT_EQ(frame->image.size(), cv::Size(64, 48));
    EXPECT_EQ(frame->image.type(), CV_8UC3);
    EXPECT_EQ(frame->index, times.size());
    times.push_back(frame->timestamp);
  }
  ASSERT_EQ(times.size(), static_cast<std::size_t>(kFrames));
  for (std::size_t i = 1; i < times.size(); ++i) {
    EXPECT_NEAR(times[i] - times[i - 1], 1.0 / kFps, 1e-3) << i;
  }
  ASSERT_TRUE(reader.Seek(5));
  const auto frame = reader.Next();
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->index, 5u);
  EXPECT_NEAR(frame->timestamp - times[0], 5.0 / kFps, 1e-3);
  EXPECT_FALSE(reader.Seek(kFrames));
}

TEST(VideoReaderTest, IndexTimestampsWhenContainerClockIsOff) {
  const auto path = WriteVideo(dropd::testing::ScratchDir() / "clip.avi");
  VideoReader::Options options;
  options.container_timestamps = false;
  VideoReader reader(path, options);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(reader.Next()->timestamp, i / kFps);
}

TEST(VideoReaderTest, MissingAndCorruptFilesAreInputErrors) {
  const auto dir = dropd::testing::ScratchDir();
  EXPECT_THAT(ErrorMessage<InputError>([&] { VideoReader r(dir / "none.mp4"); }),
              HasSubstr("video file not found"));
  const auto junk = dropd::testing::WriteFile(dir / "junk.avi", "this is not a video");
  EXPECT_THAT(ErrorMessage<InputError>([&] { VideoReader r(junk); }),
              HasSubstr("cannot open as a video"));
}

}  // namespace
}  // namespace dropd::io
