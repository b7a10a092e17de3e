#include "dropd/eval/depth_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dropd/core/errors.h"
#include "dropd/core/statistics.h"

namespace dropd::eval {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

void DepthMetricsOptions::Check() const {
  if (!(min_reference_depth >= 0.0)) {
    throw ConfigError("eval.depth.min_reference_depth", "must be >= 0");
  }
  if (!(max_reference_depth >= 0.0) ||
      (max_reference_depth > 0.0 && max_reference_depth <= min_reference_depth)) {
    throw ConfigError("eval.depth.max_reference_depth",
                      "must be 0 (no limit) or greater than min_reference_depth");
  }
}

DepthFrameMetrics ComputeDepthFrameMetrics(const cv::Mat& predicted, const cv::Mat& reference,
                                           const DepthMetricsOptions& options) {
  if (predicted.type() != CV_32FC1 || reference.type() != CV_32FC1) {
    throw InputError("", "depth metrics need CV_32FC1 depth maps in metres");
  }
  if (predicted.size() != reference.size()) {
    throw InputError("", "predicted depth is " + std::to_string(predicted.cols) + "x" +
                             std::to_string(predicted.rows) + " but the reference is " +
                             std::to_string(reference.cols) + "x" + std::to_string(reference.rows));
  }
  const double max_ref = options.max_reference_depth > 0.0
                             ? options.max_reference_depth
                             : std::numeric_limits<double>::infinity();
  double sum_sq = 0.0;
  double sum_abs = 0.0;
  double sum_rel = 0.0;
  std::vector<double> ratios;
  for (int y = 0; y < reference.rows; ++y) {
    const float* pred = predicted.ptr<float>(y);
    const float* ref = reference.ptr<float>(y);
    for (int x = 0; x < reference.cols; ++x) {
      const double p = pred[x];
      const double r = ref[x];
      if (!(p > 0.0) || !std::isfinite(p) || !(r > options.min_reference_depth) ||
          !(r <= max_ref)) {
        continue;
      }
      const double error = p - r;
      sum_sq += error * error;
      sum_abs += std::abs(error);
      sum_rel += std::abs(error) / r;
      ratios.push_back(r / p);
    }
  }
  DepthFrameMetrics metrics;
  metrics.num_pixels = static_cast<int>(ratios.size());
  if (ratios.empty()) {
    metrics.rmse = metrics.mae = metrics.abs_rel = metrics.median_scale = kNaN;
    return metrics;
  }
  const auto n = static_cast<double>(ratios.size());
  metrics.rmse = std::sqrt(sum_sq / n);
  metrics.mae = sum_abs / n;
  metrics.abs_rel = sum_rel / n;
  metrics.median_scale = stats::Median(std::move(ratios));
  return metrics;
}

DepthMetricsAccumulator::DepthMetricsAccumulator(DepthMetricsOptions options)
    : options_(std::move(options)) {
  options_.Check();
}

const DepthFrameMetrics& DepthMetricsAccumulator::Add(const cv::Mat& predicted,
                                                      const cv::Mat& reference) {
  frames_.push_back(ComputeDepthFrameMetrics(predicted, reference, options_));
  return frames_.back();
}

DepthSequenceMetrics DepthMetricsAccumulator::Summary() const {
  std::vector<double> rmse, mae, abs_rel, scale, pixels;
  DepthSequenceMetrics summary;
  for (const auto& f : frames_) {
    if (f.num_pixels == 0) {
      ++summary.num_skipped;
      continue;
    }
    rmse.push_back(f.rmse);
    mae.push_back(f.mae);
    abs_rel.push_back(f.abs_rel);
    scale.push_back(f.median_scale);
    pixels.push_back(f.num_pixels);
  }
  summary.num_frames = static_cast<int>(rmse.size());
  summary.rmse = stats::Mean(rmse);
  summary.mae = stats::Mean(mae);
  summary.abs_rel = stats::Mean(abs_rel);
  summary.rmse_cv = stats::CoefficientOfVariation(rmse);
  summary.mae_cv = stats::CoefficientOfVariation(mae);
  summary.abs_rel_cv = stats::CoefficientOfVariation(abs_rel);
  summary.scale_cv = stats::CoefficientOfVariation(scale);
  summary.median_scale = stats::Median(scale);
  summary.mean_valid_pixels = stats::Mean(pixels);
  return summary;
}

}  // namespace dropd::eval
