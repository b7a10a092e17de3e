#include "dropd/perception/keypoint_factory.h"

#include "dropd/core/errors.h"

namespace dropd::perception {

std::vector<std::string> KeypointDetectorNames() { return {"keynet", "orb"}; }

void KeypointOptions::Check() const {
  if (detector != "keynet" && detector != "orb") {
    throw ConfigError("keypoints.detector", "'" + detector + "' is not one of keynet, orb");
  }
  if (budget < 1) throw ConfigError("keypoints.budget", "must be >= 1");
  keynet.Check();
  orb.Check();
  descriptor.Check();
}

std::unique_ptr<KeypointDetector> MakeKeypointDetector(const KeypointOptions& options) {
  options.Check();
  if (options.detector == "orb") return std::make_unique<OrbDetector>(options.orb);
  KeyNetDetector::Options keynet = options.keynet;
  if (!options.model_path.empty()) keynet.model_path = options.model_path;
  return std::make_unique<KeyNetDetector>(keynet);
}

}  // namespace dropd::perception
