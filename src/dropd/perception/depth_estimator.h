#pragma once

// Interface of every source of per-pixel metric depth: monocular networks (FastDepth, Depth Anything
// V2, UniDepthV2 exports), the sensor depth of an RGB-D dataset, and the simulator's error model.
// It takes the whole InputFrame so that sensor and simulated depth can read InputFrame::depth.

#include <opencv2/core.hpp>
#include <string>

#include "dropd/io/input_frame.h"

namespace dropd::perception {

class DepthEstimator {
 public:
  virtual ~DepthEstimator() = default;

  // Depth in metres, CV_32FC1, at the full resolution of frame.image and in its raw pixel grid.
  // 0 marks pixels without a usable value (holes, out of [d_min, d_max], non-finite output).
  // Throws InputError for an unusable frame (empty image, wrong type).
  virtual cv::Mat Estimate(const io::InputFrame& frame) = 0;

  // Short identifier for logs and reports, e.g. "fastdepth" or "sensor".
  virtual std::string Name() const = 0;
  // True for sensor depth (and simulated sensor depth): the back end then uses sensor noise models.
  virtual bool IsSensor() const { return false; }
};

}  // namespace dropd::perception
