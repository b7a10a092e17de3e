#include "keypoint_test_data.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace dropd::testing {

void ExpectSameKeypoints(const std::vector<cv::KeyPoint>& expected,
                         const std::vector<cv::KeyPoint>& got) {
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(got[i].pt, expected[i].pt) << "keypoint " << i;
    EXPECT_EQ(got[i].angle, expected[i].angle) << "keypoint " << i;
  }
}

std::vector<std::filesystem::path> ClipRgbFrames(const std::filesystem::path& clip_dir) {
  std::vector<std::filesystem::path> frames;
  std::ifstream list(clip_dir / "rgb.txt");
  std::string line;
  while (std::getline(list, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string stamp;
    std::string file;
    if (fields >> stamp >> file) frames.push_back(clip_dir / file);
  }
  return frames;
}

cv::Mat LoadGray(const std::filesystem::path& path) {
  cv::Mat gray = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(gray.empty()) << "cannot read " << path;
  return gray;
}

bool PythonTorchAvailable() {
  return std::system("/usr/bin/python3 -c 'import torch' > /dev/null 2>&1") == 0;
}

void WriteFloatImage(const std::filesystem::path& path, const cv::Mat& image) {
  CV_Assert(image.type() == CV_32FC1 && image.isContinuous());
  std::ofstream out(path, std::ios::binary);
  const std::int32_t header[2] = {image.rows, image.cols};
  out.write(reinterpret_cast<const char*>(header), sizeof(header));
  out.write(reinterpret_cast<const char*>(image.ptr<float>()),
            static_cast<std::streamsize>(image.total() * sizeof(float)));
}

cv::Mat ReadFloatImage(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::int32_t header[2] = {0, 0};
  if (!in.read(reinterpret_cast<char*>(header), sizeof(header))) return {};
  if (header[0] <= 0 || header[1] <= 0) return {};
  cv::Mat image(header[0], header[1], CV_32FC1);
  if (!in.read(reinterpret_cast<char*>(image.ptr<float>()),
               static_cast<std::streamsize>(image.total() * sizeof(float)))) {
    return {};
  }
  return image;
}

}  // namespace dropd::testing
