#include "dropd/perception/depth_range.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "dropd/core/errors.h"

namespace dropd::perception {

void DepthRangeOptions::Check(const std::string& prefix) const {
  if (!(d_min >= 0.0f) || !std::isfinite(d_min)) {
    throw ConfigError(prefix + ".d_min",
                      "must be a finite number >= 0, got " + std::to_string(d_min));
  }
  if (!(d_max > d_min) || !std::isfinite(d_max)) {
    throw ConfigError(prefix + ".d_max", "must be finite and greater than " + prefix + ".d_min (" +
                                             std::to_string(d_min) + "), got " +
                                             std::to_string(d_max));
  }
  if (mode != "reject" && mode != "clamp") {
    throw ConfigError(prefix + ".range_mode", "must be 'reject' or 'clamp', got '" + mode + "'");
  }
}

DepthCleanupCounts& DepthCleanupCounts::operator+=(const DepthCleanupCounts& other) {
  non_finite += other.non_finite;
  non_positive += other.non_positive;
  rejected += other.rejected;
  clamped += other.clamped;
  valid += other.valid;
  return *this;
}

DepthCleanupCounts ApplyDepthRange(const DepthRangeOptions& options, cv::Mat* depth) {
  if (depth == nullptr || depth->type() != CV_32FC1) {
    throw InputError("", "depth maps must be CV_32FC1 (metres)");
  }
  DepthCleanupCounts counts;
  const bool clamp = options.clamp();
  for (int y = 0; y < depth->rows; ++y) {
    auto* row = depth->ptr<float>(y);
    for (int x = 0; x < depth->cols; ++x) {
      float& d = row[x];
      if (!std::isfinite(d)) {
        ++counts.non_finite;
        d = 0.0f;
      } else if (d <= 0.0f) {
        if (d < 0.0f) ++counts.non_positive;
        d = 0.0f;
      } else if (d < options.d_min || d > options.d_max) {
        if (clamp) {
          ++counts.clamped;
          d = std::clamp(d, options.d_min, options.d_max);
        } else {
          ++counts.rejected;
          d = 0.0f;
        }
      }
      if (d > 0.0f) ++counts.valid;
    }
  }
  return counts;
}

cv::Mat ResizeDepthIgnoringInvalid(const cv::Mat& depth, cv::Size size, double min_valid_weight) {
  if (depth.type() != CV_32FC1) throw InputError("", "depth maps must be CV_32FC1 (metres)");
  if (depth.size() == size) return depth.clone();
  const cv::Mat valid_mask = depth > 0.0f;
  cv::Mat out = cv::Mat::zeros(size, CV_32FC1);
  if (cv::countNonZero(valid_mask) == 0) return out;
  double lo = 0.0;
  double hi = 0.0;
  cv::minMaxLoc(depth, &lo, &hi, nullptr, nullptr, valid_mask);

  cv::Mat weight;
  valid_mask.convertTo(weight, CV_32F, 1.0 / 255.0);
  cv::Mat weighted_sum;
  cv::Mat weight_sum;
  // Invalid pixels hold 0, so resizing the depth itself gives the weighted sum of valid values.
  cv::resize(depth, weighted_sum, size, 0.0, 0.0, cv::INTER_LINEAR);
  cv::resize(weight, weight_sum, size, 0.0, 0.0, cv::INTER_LINEAR);
  const auto min_weight = static_cast<float>(min_valid_weight);
  for (int y = 0; y < size.height; ++y) {
    const float* num = weighted_sum.ptr<float>(y);
    const float* den = weight_sum.ptr<float>(y);
    float* dst = out.ptr<float>(y);
    for (int x = 0; x < size.width; ++x) {
      if (den[x] >= min_weight && den[x] > 0.0f) {
        // Rounding can push the ratio an ulp outside the inputs' range; keep it inside.
        dst[x] = std::clamp(num[x] / den[x], static_cast<float>(lo), static_cast<float>(hi));
      }
    }
  }
  return out;
}

}  // namespace dropd::perception
