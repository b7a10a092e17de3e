#pragma once

// Range handling shared by every depth source: non-finite and non-positive values become invalid
// (0), and values outside [d_min, d_max] are either rejected (0) or clamped, as the paper's "depth
// truncated to ..." ablation does. Also the hole-aware bilinear resize that brings a network-sized
// depth map back to the raw image resolution.

#include <opencv2/core.hpp>

#include <string>

namespace dropd::perception {

struct DepthRangeOptions {
  float d_min = 0.1f;   // metres; closer values are out of range
  float d_max = 10.0f;  // metres; farther values are out of range
  // "reject": out-of-range pixels become 0 (invalid); "clamp": they are set to d_min / d_max.
  std::string mode = "reject";

  // Throws ConfigError naming "<prefix>.d_min", "<prefix>.d_max", "<prefix>.range_mode".
  void Check(const std::string& prefix = "depth") const;
  bool clamp() const { return mode == "clamp"; }
};

// What ApplyDepthRange changed, for logs and the NaN accounting of network outputs.
struct DepthCleanupCounts {
  int non_finite = 0;    // NaN / +-inf, set to 0
  int non_positive = 0;  // <= 0 (already invalid or negative output), set to 0
  int rejected = 0;      // out of range, set to 0 (mode "reject")
  int clamped = 0;       // out of range, clamped (mode "clamp")
  int valid = 0;         // > 0 after the call

  DepthCleanupCounts& operator+=(const DepthCleanupCounts& other);
};

// In place on a CV_32FC1 map. Throws InputError for any other type.
DepthCleanupCounts ApplyDepthRange(const DepthRangeOptions& options, cv::Mat* depth);

// Resizes a CV_32FC1 depth map in which 0 marks invalid pixels. Each output pixel is the bilinear
// interpolation of the valid input pixels only (weights renormalised over them), so no hole or
// out-of-range value is ever blended into a valid depth; pixels whose bilinear footprint has less
// than `min_valid_weight` (0..1] of valid weight stay invalid. Output values never leave the range
// of the valid input values.
cv::Mat ResizeDepthIgnoringInvalid(const cv::Mat& depth, cv::Size size, double min_valid_weight);

}  // namespace dropd::perception
