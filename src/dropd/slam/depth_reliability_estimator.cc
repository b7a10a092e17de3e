#include "dropd/slam/depth_reliability_estimator.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "dropd/core/errors.h"

namespace dropd::slam {
namespace {

// 1 / Phi^-1(3/4): median |x| of a zero-mean Gaussian times this is its sigma.
constexpr double kMadToSigma = 1.4826;

double RobustSpread(std::vector<double> abs_log_ratios) {
  auto mid = abs_log_ratios.begin() + abs_log_ratios.size() / 2;
  std::nth_element(abs_log_ratios.begin(), mid, abs_log_ratios.end());
  return kMadToSigma * *mid;
}

}  // namespace

void DepthReliabilityOptions::Check() const {
  const std::string p = "slam.depth_reliability.";
  if (grid_cols < 1 || grid_cols > 32) throw ConfigError(p + "grid_cols", "must be in [1, 32]");
  if (grid_rows < 1 || grid_rows > 32) throw ConfigError(p + "grid_rows", "must be in [1, 32]");
  if (min_point_observations < 1) throw ConfigError(p + "min_point_observations", "must be >= 1");
  if (min_samples < 3) throw ConfigError(p + "min_samples", "must be >= 3");
  if (!(region_prior_samples >= 0.0)) throw ConfigError(p + "region_prior_samples", "must be >= 0");
  if (!(temporal_smoothing >= 0.0 && temporal_smoothing < 1.0)) {
    throw ConfigError(p + "temporal_smoothing", "must be in [0, 1)");
  }
  if (!(min_factor > 0.0)) throw ConfigError(p + "min_factor", "must be positive");
  if (!(max_factor >= min_factor)) throw ConfigError(p + "max_factor", "must be >= min_factor");
}

DepthReliabilityEstimator::DepthReliabilityEstimator(const DepthReliabilityOptions& options,
                                                     int width, int height, double nominal_relative)
    : options_(options),
      width_(std::max(width, 1)),
      height_(std::max(height, 1)),
      nominal_relative_(nominal_relative > 0.0 ? nominal_relative : 1.0),
      region_factors_(static_cast<std::size_t>(options.grid_cols * options.grid_rows), 1.0) {
  options_.Check();
}

int DepthReliabilityEstimator::RegionOf(const Vec2d& pixel) const {
  const int col = std::clamp(static_cast<int>(pixel.x() * options_.grid_cols / width_), 0,
                             options_.grid_cols - 1);
  const int row = std::clamp(static_cast<int>(pixel.y() * options_.grid_rows / height_), 0,
                             options_.grid_rows - 1);
  return row * options_.grid_cols + col;
}

double DepthReliabilityEstimator::Clamp(double factor) const {
  return std::clamp(factor, options_.min_factor, options_.max_factor);
}

bool DepthReliabilityEstimator::Update(const std::vector<Sample>& samples) {
  std::vector<double> all;
  std::vector<std::vector<double>> by_region(region_factors_.size());
  for (const Sample& s : samples) {
    if (!(s.predicted > 0.0 && s.map > 0.0)) continue;
    const double r = std::abs(std::log(s.predicted / s.map));
    if (!std::isfinite(r)) continue;
    all.push_back(r);
    by_region[RegionOf(s.pixel)].push_back(r);
  }
  if (static_cast<int>(all.size()) < options_.min_samples) return false;
  const double frame_spread = RobustSpread(all);
  // A previous estimate only exists after the first accepted frame.
  const double keep = initialised_ ? options_.temporal_smoothing : 0.0;
  frame_factor_ = Clamp(keep * frame_factor_ + (1.0 - keep) * frame_spread / nominal_relative_);
  const double k = options_.region_prior_samples;
  for (std::size_t g = 0; g < by_region.size(); ++g) {
    const double n = static_cast<double>(by_region[g].size());
    const double region_spread = n > 0.0 ? RobustSpread(by_region[g]) : frame_spread;
    // Variance-weighted shrinkage toward the frame: n real samples against k pseudo-samples.
    const double spread =
        n + k > 0.0
            ? std::sqrt((n * region_spread * region_spread + k * frame_spread * frame_spread) /
                        (n + k))
            : frame_spread;
    region_factors_[g] =
        Clamp(keep * region_factors_[g] + (1.0 - keep) * spread / nominal_relative_);
  }
  initialised_ = true;
  return true;
}

double DepthReliabilityEstimator::Factor(const Vec2d& pixel) const {
  return region_factors_[static_cast<std::size_t>(RegionOf(pixel))];
}

}  // namespace dropd::slam
