#include "dropd/slam/depth_noise_model.h"

#include <algorithm>

#include "dropd/core/errors.h"

namespace dropd::slam {

void DepthNoiseOptions::Check() const {
  if (!(sensor_quadratic >= 0.0)) throw ConfigError("slam.depth_noise.sensor_quadratic", "must be >= 0");
  if (!(sensor_min_sigma > 0.0)) throw ConfigError("slam.depth_noise.sensor_min_sigma", "must be positive");
  if (!(predicted_relative >= 0.0)) throw ConfigError("slam.depth_noise.predicted_relative", "must be >= 0");
  if (!(predicted_min_sigma > 0.0)) throw ConfigError("slam.depth_noise.predicted_min_sigma", "must be positive");
}

double DepthNoiseModel::Sigma(double depth, bool is_sensor) const {
  if (is_sensor) return std::max(options_.sensor_min_sigma, options_.sensor_quadratic * depth * depth);
  return std::max(options_.predicted_min_sigma, options_.predicted_relative * depth);
}

}  // namespace dropd::slam
