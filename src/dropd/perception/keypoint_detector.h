#pragma once

// Interface of keypoint detectors (Key.Net, ORB/FAST). Detectors return up to `budget` keypoints in
// the raw pixel grid of the grayscale image, spread over the image, each with a response, an octave
// (pyramid level) and an orientation angle in degrees (intensity centroid), ready for ORB
// description.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace dropd::perception {

class KeypointDetector {
 public:
  virtual ~KeypointDetector() = default;

  // gray: CV_8UC1. Throws InputError for an empty or wrongly typed image.
  virtual std::vector<cv::KeyPoint> Detect(const cv::Mat& gray, int budget) = 0;
  virtual std::string Name() const = 0;
};

}  // namespace dropd::perception
