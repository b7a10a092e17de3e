#pragma once

// A decorator that rescales another estimator's depth with one of the paper's scaling strategies
// (ablation "Depth Scaling Strategies"): "raw" passes predictions through, "global" multiplies by
// one fixed scale for the whole sequence (an offline calibration, from the configuration), and
// "oracle" median-scales every frame to the sensor depth in InputFrame::depth (an upper bound that
// needs ground truth, for ablations only). Range truncation is the inner estimator's d_min/d_max.

#include <memory>
#include <string>

#include "dropd/perception/depth_estimator.h"
#include "dropd/perception/depth_range.h"

namespace dropd::perception {

class ScaledDepthEstimator : public DepthEstimator {
 public:
  struct Options {
    std::string strategy = "raw";  // "raw" | "global" | "oracle"
    double global_scale = 1.0;     // "global": depth *= global_scale
    // "oracle": a frame with fewer pixels valid in both maps keeps its unscaled depth (warned),
    // since a median over a handful of pixels is no calibration.
    int min_oracle_pixels = 1000;

    // Throws ConfigError naming "depth.scaling", "depth.global_scale", ...
    void Check() const;
  };

  ScaledDepthEstimator(std::unique_ptr<DepthEstimator> inner, Options options);

  // Throws InputError when "oracle" is used on a frame without sensor depth.
  cv::Mat Estimate(const io::InputFrame& frame) override;
  std::string Name() const override;
  bool IsSensor() const override { return inner_->IsSensor(); }
  std::optional<double> RelativeSigma() const override { return inner_->RelativeSigma(); }

  // Scale applied to the last frame (1 for "raw"; NaN if "oracle" could not compute one).
  double last_scale() const { return last_scale_; }

 private:
  std::unique_ptr<DepthEstimator> inner_;
  Options options_;
  double last_scale_ = 1.0;
};

// Median over pixels valid (> 0) in both maps of reference / predicted, and how many pixels that
// used; NaN when none. The statistic of the "oracle" strategy and of the depth evaluator's scale.
double MedianDepthRatio(const cv::Mat& reference, const cv::Mat& predicted, int* num_pixels);

}  // namespace dropd::perception
