#pragma once

// Reads a keypoint's metric depth from a dense depth map at its raw (distorted) pixel position,
// the grid depth maps live in. Pixels holding 0 (or a non-finite value) have no usable depth and
// are never averaged in: nearest lookup returns 0 there, bilinear lookup renormalises over the
// valid ones of the four neighbours. Across a depth edge bilinear weights would invent a depth
// between foreground and background, so when the valid neighbours disagree by more than a ratio
// the nearest valid neighbour is used instead.

#include <opencv2/core.hpp>

#include <string>

namespace dropd::frontend {

enum class DepthInterpolation { kNearest, kBilinear };

// "nearest" | "bilinear"; ConfigError (key frontend.depth_lookup) otherwise.
DepthInterpolation ParseDepthInterpolation(const std::string& name);
std::string ToString(DepthInterpolation mode);

class DepthSampler {
 public:
  struct Options {
    DepthInterpolation interpolation =
        DepthInterpolation::kNearest;  // as RGB-D ORB-SLAM reads depth
    // Bilinear only: if max / min of the valid neighbours exceeds this, take the nearest valid
    // neighbour (1.1 = the neighbours lie within 10% of each other on a smooth surface).
    double max_neighbour_ratio = 1.1;
    void Check() const;  // ConfigError "frontend.*"
  };

  explicit DepthSampler(const Options& options);
  DepthSampler() : DepthSampler(Options{}) {}

  // depth: CV_32FC1 metres, 0 = invalid. Returns metres, or 0 when no valid depth is there.
  double Sample(const cv::Mat& depth, const cv::Point2f& pixel) const;

 private:
  Options options_;
};

}  // namespace dropd::frontend
