#include "dropd/slam/depth_prior_preset.h"

#include "dropd/core/errors.h"

namespace dropd::slam {
namespace {

// The fixed relative depth sigma of the paper-like back ends, whatever the network: the width
// every earlier comparison used (docs/results.md); DropD's default follows the depth model's
// declared error instead (depth_noise_model.h).
constexpr double kFixedPredictedRelative = 0.12;

}  // namespace

std::vector<std::string> DepthPriorPresetNames() { return {"doubt", "fixed", "orbslam3"}; }

void ApplyDepthPriorPreset(const std::string& name, DepthNoiseOptions* noise,
                           DepthReliabilityOptions* reliability) {
  const DepthNoiseOptions defaults;
  if (name == "doubt") {
    noise->weighting = DepthWeighting::kRelative;
    noise->loss = DepthPriorLoss::kSplitCauchy;
    noise->predicted_relative = defaults.predicted_relative;
    noise->predicted_relative_from_model = defaults.predicted_relative_from_model;
    noise->predicted_correlation = defaults.predicted_correlation;
    noise->sensor_correlation = defaults.sensor_correlation;
    noise->predicted_evidence_gain = defaults.predicted_evidence_gain;
    noise->sensor_evidence_gain = defaults.sensor_evidence_gain;
    noise->point_uncertainty_in_tracking = defaults.point_uncertainty_in_tracking;
    reliability->enabled = true;
  } else if (name == "fixed" || name == "orbslam3") {
    noise->weighting = name == "orbslam3" ? DepthWeighting::kOrbSlam3 : DepthWeighting::kRelative;
    noise->loss = DepthPriorLoss::kJointHuber;
    noise->predicted_relative = kFixedPredictedRelative;
    noise->predicted_relative_from_model = false;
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
