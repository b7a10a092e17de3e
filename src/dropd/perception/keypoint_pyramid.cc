#include "dropd/perception/keypoint_pyramid.h"

#include <algorithm>
#include <cmath>

namespace dropd::perception {
namespace {

template <typename T>
void AccumulateMoments(const cv::Mat& level, int cx, int cy, int radius, double* m10, double* m01) {
  const int r2 = radius * radius;
  for (int dy = -radius; dy <= radius; ++dy) {
    const int y = cy + dy;
    if (y < 0 || y >= level.rows) continue;
    const T* row = level.ptr<T>(y);
    for (int dx = -radius; dx <= radius; ++dx) {
      const int x = cx + dx;
      if (x < 0 || x >= level.cols || dx * dx + dy * dy > r2) continue;
      const double v = static_cast<double>(row[x]);
      *m10 += dx * v;
      *m01 += dy * v;
    }
  }
}

}  // namespace

cv::Point2f LevelToImage(const cv::Point2f& level_pt, cv::Size level_size, cv::Size image_size) {
  const double sx = static_cast<double>(image_size.width) / level_size.width;
  const double sy = static_cast<double>(image_size.height) / level_size.height;
  return {static_cast<float>((level_pt.x + 0.5) * sx - 0.5),
          static_cast<float>((level_pt.y + 0.5) * sy - 0.5)};
}

cv::Point2f ImageToLevel(const cv::Point2f& image_pt, cv::Size image_size, cv::Size level_size) {
  return LevelToImage(image_pt, image_size, level_size);
}

cv::Size LevelSize(cv::Size image_size, double scale) {
  return {std::max(1, static_cast<int>(std::lround(image_size.width / scale))),
          std::max(1, static_cast<int>(std::lround(image_size.height / scale)))};
}

float IntensityCentroidAngle(const cv::Mat& level, const cv::Point2f& level_pt, int radius) {
  const int cx = static_cast<int>(std::lround(level_pt.x));
  const int cy = static_cast<int>(std::lround(level_pt.y));
  double m10 = 0.0;
  double m01 = 0.0;
  if (level.depth() == CV_8U) {
    AccumulateMoments<unsigned char>(level, cx, cy, radius, &m10, &m01);
  } else {
    CV_Assert(level.depth() == CV_32F);
    AccumulateMoments<float>(level, cx, cy, radius, &m10, &m01);
  }
  if (m10 == 0.0 && m01 == 0.0) return 0.0f;
  double degrees = std::atan2(m01, m10) * 180.0 / CV_PI;
  if (degrees < 0.0) degrees += 360.0;
  return degrees >= 360.0 ? 0.0f : static_cast<float>(degrees);
}

void OrientOnLevels(const std::vector<cv::Mat>& levels, cv::Size image_size,
                    std::vector<cv::KeyPoint>* keypoints) {
  for (cv::KeyPoint& kp : *keypoints) {
    const cv::Mat& level = levels[static_cast<std::size_t>(kp.octave)];
    kp.angle = IntensityCentroidAngle(level, ImageToLevel(kp.pt, image_size, level.size()));
  }
}

}  // namespace dropd::perception
