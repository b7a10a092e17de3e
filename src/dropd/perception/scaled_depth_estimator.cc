#include "dropd/perception/scaled_depth_estimator.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "dropd/core/errors.h"

namespace dropd::perception {

void ScaledDepthEstimator::Options::Check() const {
  if (strategy != "raw" && strategy != "global" && strategy != "oracle") {
    throw ConfigError("depth.scaling",
                      "must be 'raw', 'global' or 'oracle', got '" + strategy + "'");
  }
  if (!(global_scale > 0.0) || !std::isfinite(global_scale)) {
    throw ConfigError("depth.global_scale", "must be a positive finite number");
  }
  if (min_oracle_pixels < 1) throw ConfigError("depth.min_oracle_pixels", "must be >= 1");
}

ScaledDepthEstimator::ScaledDepthEstimator(std::unique_ptr<DepthEstimator> inner, Options options)
    : inner_(std::move(inner)), options_(std::move(options)) {
  if (!inner_) throw ConfigError("depth.model", "ScaledDepthEstimator needs an inner estimator");
  options_.Check();
}

std::string ScaledDepthEstimator::Name() const {
  return options_.strategy == "raw" ? inner_->Name() : inner_->Name() + "+" + options_.strategy;
}

cv::Mat ScaledDepthEstimator::Estimate(const io::InputFrame& frame) {
  if (options_.strategy == "oracle" && !frame.has_depth()) {
    throw InputError(frame.image_path, "depth.scaling 'oracle' needs sensor depth in every frame");
  }
  cv::Mat depth = inner_->Estimate(frame);
  if (options_.strategy == "raw") {
    last_scale_ = 1.0;
    return depth;
  }
  double scale = options_.global_scale;
  if (options_.strategy == "oracle") {
    if (frame.depth.size() != depth.size() || frame.depth.type() != CV_32FC1) {
      throw InputError(frame.image_path, "sensor depth must be CV_32FC1 at the image resolution");
    }
    int pixels = 0;
    scale = MedianDepthRatio(frame.depth, depth, &pixels);
    if (pixels < options_.min_oracle_pixels) {
      spdlog::warn("oracle scaling: frame {} has only {} pixels valid in both maps, left unscaled",
                   frame.index, pixels);
      last_scale_ = std::numeric_limits<double>::quiet_NaN();
      return depth;
    }
  }
  last_scale_ = scale;
  depth *= scale;  // invalid pixels stay 0
  return depth;
}

double MedianDepthRatio(const cv::Mat& reference, const cv::Mat& predicted, int* num_pixels) {
  CV_Assert(reference.type() == CV_32FC1 && predicted.type() == CV_32FC1 &&
            reference.size() == predicted.size());
  std::vector<float> ratios;
  ratios.reserve(reference.total());
  for (int y = 0; y < reference.rows; ++y) {
    const float* ref = reference.ptr<float>(y);
    const float* pred = predicted.ptr<float>(y);
    for (int x = 0; x < reference.cols; ++x) {
      if (ref[x] > 0.0f && pred[x] > 0.0f && std::isfinite(ref[x]) && std::isfinite(pred[x])) {
        ratios.push_back(ref[x] / pred[x]);
      }
    }
  }
  if (num_pixels != nullptr) *num_pixels = static_cast<int>(ratios.size());
  if (ratios.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2);
  std::nth_element(ratios.begin(), mid, ratios.end());
  double median = *mid;
  if (ratios.size() % 2 == 0) {  // even count: mean of the two middle values, as numpy does
    median = 0.5 * (median + *std::max_element(ratios.begin(), mid));
  }
  return median;
}

}  // namespace dropd::perception
