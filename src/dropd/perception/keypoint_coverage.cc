#include "dropd/perception/keypoint_coverage.h"

#include "dropd/core/errors.h"

namespace dropd::perception {

double KeypointCoverage(const std::vector<cv::KeyPoint>& keypoints, cv::Size image_size,
                        int cell_px) {
  if (cell_px <= 0) throw ConfigError("coverage.cell_px", "must be positive");
  if (image_size.width <= 0 || image_size.height <= 0) return 0.0;
  const int cols = (image_size.width + cell_px - 1) / cell_px;
  const int rows = (image_size.height + cell_px - 1) / cell_px;
  std::vector<char> hit(static_cast<std::size_t>(cols) * rows, 0);
  for (const cv::KeyPoint& kp : keypoints) {
    if (!(kp.pt.x >= 0.0f && kp.pt.y >= 0.0f && kp.pt.x < image_size.width &&
          kp.pt.y < image_size.height)) {
      continue;
    }
    const int cx = static_cast<int>(kp.pt.x) / cell_px;
    const int cy = static_cast<int>(kp.pt.y) / cell_px;
    hit[static_cast<std::size_t>(cy) * cols + cx] = 1;
  }
  std::size_t covered = 0;
  for (const char h : hit) covered += h ? 1 : 0;
  return static_cast<double>(covered) / static_cast<double>(hit.size());
}

}  // namespace dropd::perception
