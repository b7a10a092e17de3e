#include "dropd/slam/depth_noise_model.h"

#include <algorithm>
#include <cmath>

#include "dropd/core/errors.h"

namespace dropd::slam {

DepthWeighting ParseDepthWeighting(const std::string& name) {
  if (name == "relative") return DepthWeighting::kRelative;
  if (name == "orbslam3") return DepthWeighting::kOrbSlam3;
  throw ConfigError("slam.depth_noise.weighting",
                    "unknown value '" + name + "' (relative, orbslam3)");
}

std::string DepthWeightingName(DepthWeighting weighting) {
  return weighting == DepthWeighting::kOrbSlam3 ? "orbslam3" : "relative";
}

DepthPriorLoss ParseDepthPriorLoss(const std::string& name) {
  if (name == "joint_huber") return DepthPriorLoss::kJointHuber;
  if (name == "split_cauchy") return DepthPriorLoss::kSplitCauchy;
  throw ConfigError("slam.depth_noise.loss",
                    "unknown value '" + name + "' (joint_huber, split_cauchy)");
}

std::string DepthPriorLossName(DepthPriorLoss loss) {
  return loss == DepthPriorLoss::kJointHuber ? "joint_huber" : "split_cauchy";
}

void DepthNoiseOptions::Check() const {
  const std::string p = "slam.depth_noise.";
  if (!(sensor_quadratic >= 0.0)) throw ConfigError(p + "sensor_quadratic", "must be >= 0");
  if (!(sensor_min_sigma > 0.0)) throw ConfigError(p + "sensor_min_sigma", "must be positive");
  if (!(predicted_relative >= 0.0)) throw ConfigError(p + "predicted_relative", "must be >= 0");
  if (!(predicted_min_sigma > 0.0))
    throw ConfigError(p + "predicted_min_sigma", "must be positive");
  if (!(orbslam_bf > 0.0)) throw ConfigError(p + "orbslam_bf", "must be positive");
  if (!(orbslam_th_depth > 0.0)) throw ConfigError(p + "orbslam_th_depth", "must be positive");
  if (!(cauchy_scale > 0.0)) throw ConfigError(p + "cauchy_scale", "must be positive");
  if (!(chi2_1d > 0.0)) throw ConfigError(p + "chi2_1d", "must be positive");
  if (!(predicted_correlation >= 0.0 && predicted_correlation <= 1.0)) {
    throw ConfigError(p + "predicted_correlation", "must be in [0, 1]");
  }
  if (!(sensor_correlation >= 0.0 && sensor_correlation <= 1.0)) {
    throw ConfigError(p + "sensor_correlation", "must be in [0, 1]");
  }
  if (!(predicted_evidence_gain >= 0.0))
    throw ConfigError(p + "predicted_evidence_gain", "must be >= 0");
  if (!(sensor_evidence_gain >= 0.0)) throw ConfigError(p + "sensor_evidence_gain", "must be >= 0");
}

double DepthNoiseModel::Sigma(double depth, bool is_sensor, double pixel_sigma) const {
  if (options_.weighting == DepthWeighting::kOrbSlam3) {
    // u_R = u - bf / d with the pixel sigma of u: sigma_d = sigma_u * d^2 / bf (first order).
    return pixel_sigma * depth * depth / options_.orbslam_bf;
  }
  if (is_sensor)
    return std::max(options_.sensor_min_sigma, options_.sensor_quadratic * depth * depth);
  return std::max(options_.predicted_min_sigma, options_.predicted_relative * depth);
}

bool DepthNoiseModel::HasPrior(double depth) const {
  if (!(depth > 0.0)) return false;
  return options_.weighting != DepthWeighting::kOrbSlam3 || depth <= options_.orbslam_th_depth;
}

double DepthNoiseModel::CorrelationWeight(int n, bool is_sensor) const {
  if (n <= 1) return 1.0;
  const double rho = is_sensor ? options_.sensor_correlation : options_.predicted_correlation;
  return 1.0 / (1.0 + (n - 1) * rho);
}

double DepthNoiseModel::EvidenceWeight(double sigma_prior, double sigma_triangulated,
                                       bool is_sensor) const {
  const double gain = is_sensor ? options_.sensor_evidence_gain : options_.predicted_evidence_gain;
  if (gain <= 0.0 || !(sigma_triangulated > 0.0) || !std::isfinite(sigma_triangulated)) return 1.0;
  const double ratio = sigma_prior / sigma_triangulated;
  return 1.0 / (1.0 + gain * ratio * ratio);
}

}  // namespace dropd::slam
