#pragma once

// What the renderer produces for one frame. Depth and instance ids are exact at pixel centres;
// only the colour image is antialiased, blurred and noisy.

#include <opencv2/core.hpp>

namespace dropd::sim {

struct RenderedFrame {
  cv::Mat image;     // CV_8UC3 BGR
  cv::Mat depth;     // CV_32FC1 metres along the optical axis (z), 0 where nothing was hit
  cv::Mat instance;  // CV_16UC1 instance ids, 0 = background
  cv::Mat photo;     // CV_8UC1, 255 where the pixel centre sees a photograph (SurfaceStyle::kPhoto)
};

}  // namespace dropd::sim
