#include "dropd/perception/keypoint_repeatability.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "dropd/perception/keypoint_pyramid.h"

namespace dropd::perception {

std::vector<double> WarpedKeypointDistances(const std::vector<cv::KeyPoint>& original,
                                            const std::vector<cv::KeyPoint>& warped,
                                            const cv::Mat& affine, cv::Size size, int border_px) {
  std::vector<cv::Point2f> points;
  points.reserve(original.size());
  for (const cv::KeyPoint& kp : original) points.push_back(kp.pt);
  std::vector<cv::Point2f> mapped;
  if (!points.empty()) cv::transform(points, mapped, affine);
  const float b = static_cast<float>(border_px);
  std::vector<double> out;
  for (const cv::Point2f& p : mapped) {
    if (p.x < b || p.y < b || p.x > static_cast<float>(size.width - 1) - b ||
        p.y > static_cast<float>(size.height - 1) - b) {
      continue;
    }
    double best = std::numeric_limits<double>::infinity();
    for (const cv::KeyPoint& kp : warped) {
      best = std::min(best, static_cast<double>(cv::norm(kp.pt - p)));
    }
    out.push_back(best);
  }
  return out;
}

std::vector<cv::Mat> LocalMaximumMasks(const std::vector<cv::Mat>& scores, float floor) {
  std::vector<cv::Mat> masks;
  masks.reserve(scores.size());
  for (const cv::Mat& score : scores) {
    cv::Mat dilated;
    cv::dilate(score, dilated, cv::Mat());  // 3 x 3
    masks.push_back((score >= dilated) & (score > floor));
  }
  return masks;
}

std::vector<double> DistancesToNearestMarked(const std::vector<cv::KeyPoint>& keypoints,
                                             const std::vector<cv::Mat>& masks, cv::Size image_size,
                                             int search_px) {
  std::vector<double> out;
  out.reserve(keypoints.size());
  for (const cv::KeyPoint& kp : keypoints) {
    const cv::Mat& mask = masks.at(static_cast<std::size_t>(kp.octave));
    const cv::Point2f p = ImageToLevel(kp.pt, image_size, mask.size());
    const int cx = static_cast<int>(std::lround(p.x));
    const int cy = static_cast<int>(std::lround(p.y));
    double best = search_px + 1;
    for (int y = std::max(0, cy - search_px); y <= std::min(mask.rows - 1, cy + search_px); ++y) {
      const uint8_t* row = mask.ptr<uint8_t>(y);
      for (int x = std::max(0, cx - search_px); x <= std::min(mask.cols - 1, cx + search_px); ++x) {
        if (row[x] != 0) best = std::min(best, static_cast<double>(std::hypot(x - p.x, y - p.y)));
      }
    }
    out.push_back(best);
  }
  return out;
}

double FractionAtMost(const std::vector<double>& values, double bound) {
  if (values.empty()) return 0.0;
  const auto n = std::count_if(values.begin(), values.end(), [&](double v) { return v <= bound; });
  return static_cast<double>(n) / static_cast<double>(values.size());
}

}  // namespace dropd::perception
