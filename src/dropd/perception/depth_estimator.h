#pragma once

// Interface of every source of per-pixel metric depth: monocular networks (FastDepth, Depth Anything
// V2, UniDepthV2 exports), the sensor depth of an RGB-D dataset, and the simulator's error model.
// It takes the whole InputFrame so that sensor and simulated depth can read InputFrame::depth.

#include <opencv2/core.hpp>
#include <optional>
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
  // The relative sigma (fraction of depth) of this source's predictions after per-frame scale
  // alignment, as measured for the model, which the back end's depth priors take unless the
  // config sets slam.depth_noise.predicted_relative; nullopt = not declared. Networks differ by
  // more than 2x here (FastDepth vs Depth Anything V2), and a prior narrower than the real error
  // holds the map in the network's shape while a wider one throws information away.
  virtual std::optional<double> RelativeSigma() const { return std::nullopt; }

 protected:
  // An options field's declared sigma: 0 (or less) stands for "not declared".
  static std::optional<double> DeclaredSigma(double relative_sigma) {
    if (relative_sigma > 0.0) return relative_sigma;
    return std::nullopt;
  }
};

}  // namespace dropd::perception
