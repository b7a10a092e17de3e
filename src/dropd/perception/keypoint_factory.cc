#include "dropd/perception/keypoint_factory.h"

#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"

namespace dropd::perception {

std::vector<std::string> KeypointDetectorNames() { return {"keynet", "orb"}; }

void KeypointOptions::Check() const {
  if (detector != "keynet" && detector != "orb") {
    throw ConfigError("keypoints.detector", "'" + detector + "' is not one of keynet, orb");
  }
  CheckIntRange("keypoints.budget", budget, 1, kMaxFeatureBudget);
  selection.Check();
  keynet.Check();
  orb.Check();
  descriptor.Check();
}

std::unique_ptr<KeypointDetector> MakeKeypointDetector(const KeypointOptions& options) {
  options.Check();
  if (options.detector == "orb") {
    OrbDetector::Options orb = options.orb;
    orb.selection = options.selection;
    return std::make_unique<OrbDetector>(orb);
  }
  KeyNetDetector::Options keynet = options.keynet;
  keynet.selection = options.selection;
  if (!options.model_path.empty()) keynet.model_path = options.model_path;
  return std::make_unique<KeyNetDetector>(keynet);
}

}  // namespace dropd::perception
