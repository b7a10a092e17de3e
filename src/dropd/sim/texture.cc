#include "dropd/sim/texture.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>

#include "dropd/core/assert.h"

namespace dropd::sim {

Texture::Texture(const cv::Mat& bgr) {
  DROPD_ASSERT(!bgr.empty() && bgr.type() == CV_8UC3, "texture needs a CV_8UC3 image");
  levels_.push_back(MakeLevel(bgr, bgr.cols, bgr.rows));
  cv::Mat current = bgr;
  while (current.cols > 1 || current.rows > 1) {
    cv::Mat next;
    cv::resize(current, next,
               cv::Size(std::max(1, current.cols / 2), std::max(1, current.rows / 2)), 0, 0,
               cv::INTER_AREA);
    levels_.push_back(MakeLevel(next, bgr.cols, bgr.rows));
    current = next;
  }
}

Texture::Level Texture::MakeLevel(const cv::Mat& bgr, int base_width, int base_height) {
  Level level;
  level.width = bgr.cols;
  level.height = bgr.rows;
  level.scale_u = static_cast<float>(bgr.cols) / static_cast<float>(base_width);
  level.scale_v = static_cast<float>(bgr.rows) / static_cast<float>(base_height);
  level.tiles_x = (bgr.cols + kTileSize - 1) / kTileSize;
  const int tiles_y = (bgr.rows + kTileSize - 1) / kTileSize;
  level.texels.assign(static_cast<std::size_t>(level.tiles_x) * tiles_y * kTileSize * kTileSize, 0);
  for (int y = 0; y < bgr.rows; ++y) {
    const auto* row = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      level.texels[level.Index(x, y)] = static_cast<std::uint32_t>(row[x][0]) |
                                        (static_cast<std::uint32_t>(row[x][1]) << 8) |
                                        (static_cast<std::uint32_t>(row[x][2]) << 16);
    }
  }
  return level;
}

}  // namespace dropd::sim
