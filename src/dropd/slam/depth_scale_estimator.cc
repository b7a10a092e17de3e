#include "dropd/slam/depth_scale_estimator.h"

#include <cmath>

#include "dropd/core/errors.h"
#include "dropd/core/statistics.h"

namespace dropd::slam {

DepthScaleMode ParseDepthScaleMode(const std::string& name) {
  if (name == "raw") return DepthScaleMode::kRaw;
  if (name == "global") return DepthScaleMode::kGlobal;
  if (name == "map_consistent") return DepthScaleMode::kMapConsistent;
  if (name == "auto") return DepthScaleMode::kAuto;
  throw ConfigError("slam.depth_scale.mode",
                    "expected raw|global|map_consistent|auto, got '" + name + "'");
}

std::string DepthScaleModeName(DepthScaleMode mode) {
  switch (mode) {
    case DepthScaleMode::kRaw:
      return "raw";
    case DepthScaleMode::kGlobal:
      return "global";
    case DepthScaleMode::kMapConsistent:
      return "map_consistent";
    case DepthScaleMode::kAuto:
      return "auto";
  }
  return "raw";
}

void DepthScaleOptions::Check() const {
  if (!(global_factor > 0.0) || !std::isfinite(global_factor)) {
    throw ConfigError("slam.depth_scale.global_factor", "must be a positive number");
  }
  if (min_samples < 3) throw ConfigError("slam.depth_scale.min_samples", "must be >= 3");
  if (!(mad_threshold > 0.0))
    throw ConfigError("slam.depth_scale.mad_threshold", "must be positive");
  if (!(max_change > 0.0)) throw ConfigError("slam.depth_scale.max_change", "must be positive");
  if (!(smoothing >= 0.0 && smoothing < 1.0))
    throw ConfigError("slam.depth_scale.smoothing", "must be in [0, 1)");
  if (!(follow_after_travel >= 0.0) || !std::isfinite(follow_after_travel)) {
    throw ConfigError("slam.depth_scale.follow_after_travel", "must be a finite number >= 0");
  }
  if (!(follow_from_start_relative_sigma >= 0.0) ||
      !std::isfinite(follow_from_start_relative_sigma)) {
    throw ConfigError("slam.depth_scale.follow_from_start_relative_sigma",
                      "must be a finite number >= 0");
  }
}

DepthScaleEstimator::DepthScaleEstimator(const DepthScaleOptions& options)
    : options_(options), factor_(options.ReferenceFactor()) {}

std::optional<double> DepthScaleEstimator::RobustRatio(
    const std::vector<double>& map_depths, const std::vector<double>& raw_depths) const {
  std::vector<double> ratios;
  ratios.reserve(map_depths.size());
  for (std::size_t i = 0; i < map_depths.size() && i < raw_depths.size(); ++i) {
    if (map_depths[i] > 0.0 && raw_depths[i] > 0.0) ratios.push_back(map_depths[i] / raw_depths[i]);
  }
  if (static_cast<int>(ratios.size()) < options_.min_samples) return std::nullopt;
  const double median = stats::Median(ratios);
  std::vector<double> deviations;
  deviations.reserve(ratios.size());
  for (double r : ratios) deviations.push_back(std::abs(r - median));
  const double mad = stats::Median(deviations);
  std::vector<double> kept;
  for (double r : ratios) {
    if (std::abs(r - median) <= options_.mad_threshold * mad + 1e-12) kept.push_back(r);
  }
  if (static_cast<int>(kept.size()) < options_.min_samples) return std::nullopt;
  const double estimate = stats::Median(kept);
  if (std::abs(estimate / factor_ - 1.0) > options_.max_change) return std::nullopt;
  return estimate;
}

std::optional<double> DepthScaleEstimator::Update(const std::vector<double>& map_depths,
                                                  const std::vector<double>& raw_depths) {
  if (options_.mode != DepthScaleMode::kMapConsistent && options_.mode != DepthScaleMode::kAuto) {
    return std::nullopt;
  }
  const auto estimate = RobustRatio(map_depths, raw_depths);
  if (!estimate) return std::nullopt;
  factor_ = options_.smoothing * factor_ + (1.0 - options_.smoothing) * *estimate;
  return factor_;
}

}  // namespace dropd::slam
