#include "dropd/slam/depth_prior_preset.h"

#include "dropd/core/errors.h"

namespace dropd::slam {

std::vector<std::string> DepthPriorPresetNames() { return {"doubt", "fixed", "orbslam3"}; }

void ApplyDepthPriorPreset(const std::string& name, DepthNoiseOptions* noise,
                           DepthReliabilityOptions* reliability) {
  const DepthNoiseOptions defaults;
  if (name == "doubt") {
    noise->weighting = DepthWeighting::kRelative;
    noise->loss = DepthPriorLoss::kSplitCauchy;
    noise->predicted_correlation = defaults.predicted_correlation;
    noise->sensor_correlation = defaults.sensor_correlation;
    noise->predicted_evidence_gain = defaults.predicted_evidence_gain;
    noise->sensor_evidence_gain = defaults.sensor_evidence_gain;
    noise->point_uncertainty_in_tracking = defaults.point_uncertainty_in_tracking;
    reliability->enabled = true;
  } else if (name == "fixed" || name == "orbslam3") {
    noise->weighting = name == "orbslam3" ? DepthWeighting::kOrbSlam3 : DepthWeighting::kRelative;
    noise->loss = DepthPriorLoss::kJointHuber;
    noise->predicted_correlation = 0.0;
    noise->sensor_correlation = 0.0;
    noise->predicted_evidence_gain = 0.0;
    noise->sensor_evidence_gain = 0.0;
    noise->point_uncertainty_in_tracking = false;
    reliability->enabled = false;
  } else {
    throw ConfigError("slam.depth_prior", "unknown value '" + name + "' (doubt, fixed, orbslam3)");
  }
}

}  // namespace dropd::slam
