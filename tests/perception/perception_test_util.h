#pragma once

// Shared helpers of the perception tests: OpenCV's sample images (opencv-doc), frames of the real
// fr1/xyz clip read directly with cv::imread (independent of the io layer), and model lookups.

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/test_env.h"
#include "dropd/io/input_frame.h"

namespace dropd::testing {

// /usr/share/doc/opencv-doc/examples/data/<name> if present.
std::optional<std::filesystem::path> OpencvSample(const std::string& name);
std::string MissingSampleMessage(const std::string& name);

// Frame `index` (0-based, in rgb.txt order) of the fr1/xyz clip under `clip`, with the depth PNG
// whose timestamp is closest (metres, CV_32FC1). Empty image if the files are missing.
io::InputFrame LoadTumFrame(const std::filesystem::path& clip, int index);

io::InputFrame FrameFromImage(const cv::Mat& image, const std::string& path = "");

// Copies the first `bytes` bytes of `source` into `target` (a truncated model file).
void WriteTruncatedCopy(const std::filesystem::path& source, const std::filesystem::path& target,
                        std::size_t bytes);

}  // namespace dropd::testing

// Binds `var` to an OpenCV sample image path, or skips (fails in CI) the current test.
#define DROPD_REQUIRE_SAMPLE(var, name)                             \
  const auto var##_optional = ::dropd::testing::OpencvSample(name); \
  if (!var##_optional) {                                            \
    if (::dropd::testing::InCi()) {                                 \
      FAIL() << ::dropd::testing::MissingSampleMessage(name);       \
    } else {                                                        \
      GTEST_SKIP() << ::dropd::testing::MissingSampleMessage(name); \
    }                                                               \
  }                                                                 \
  const std::filesystem::path var = *var##_optional
