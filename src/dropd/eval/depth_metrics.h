#pragma once

// The depth accuracy and temporal-consistency metrics of the paper's Table "Temporal consistency
// analysis": per frame RMSE, MAE and AbsRel of predicted against reference (sensor) depth over
// pixels valid in both, and the median scale (median over those pixels of reference / predicted);
// per sequence their means, their coefficients of variation across frames (CV = sigma / mu,
// population sigma), the Scale CV and the median of the per-frame scales.

#include <opencv2/core.hpp>

#include <vector>

namespace dropd::eval {

struct DepthMetricsOptions {
  // Reference pixels outside (min_reference_depth, max_reference_depth] are ignored (unreliable
  // sensor range); max 0 = no upper limit. Predicted 0 always means "no prediction".
  double min_reference_depth = 0.0;
  double max_reference_depth = 0.0;

  // Throws ConfigError naming "eval.depth.<key>".
  void Check() const;
};

struct DepthFrameMetrics {
  double rmse = 0.0;          // metres
  double mae = 0.0;           // metres
  double abs_rel = 0.0;       // mean |pred - ref| / ref
  double median_scale = 0.0;  // median of ref / pred
  int num_pixels = 0;         // pixels valid in both maps; 0 -> the metrics are NaN
};

struct DepthSequenceMetrics {
  int num_frames = 0;   // frames with at least one common valid pixel
  int num_skipped = 0;  // frames without any
  double rmse = 0.0;    // means over frames
  double mae = 0.0;
  double abs_rel = 0.0;
  double rmse_cv = 0.0;  // coefficients of variation over frames
  double mae_cv = 0.0;
  double abs_rel_cv = 0.0;
  double scale_cv = 0.0;      // CV of the per-frame median scales
  double median_scale = 0.0;  // median of the per-frame median scales
  double mean_valid_pixels = 0.0;
};

// predicted, reference: CV_32FC1 metres of the same size, 0 = invalid. Throws InputError for a
// type or size mismatch.
DepthFrameMetrics ComputeDepthFrameMetrics(const cv::Mat& predicted, const cv::Mat& reference,
                                           const DepthMetricsOptions& options = {});

// Collects per-frame metrics over a sequence and summarises them.
class DepthMetricsAccumulator {
 public:
  explicit DepthMetricsAccumulator(DepthMetricsOptions options = {});

  const DepthFrameMetrics& Add(const cv::Mat& predicted, const cv::Mat& reference);
  DepthSequenceMetrics Summary() const;
  const std::vector<DepthFrameMetrics>& frames() const { return frames_; }

 private:
  DepthMetricsOptions options_;
  std::vector<DepthFrameMetrics> frames_;
};

}  // namespace dropd::eval
