#pragma once

// Builds the configured keypoint detector ("keynet" | "orb") with the feature budget and model
// path, the one place the rest of DropD (front end, CLI, benchmarks) creates detectors.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "dropd/perception/keynet_detector.h"
#include "dropd/perception/keypoint_detector.h"
#include "dropd/perception/keypoint_selection.h"
#include "dropd/perception/orb_descriptor_extractor.h"
#include "dropd/perception/orb_detector.h"

namespace dropd::perception {

struct KeypointOptions {
  std::string detector = "keynet";   // "keynet" (the paper's) or "orb" (ablation)
  int budget = 1000;                 // keypoints per frame; the paper evaluates 1000/2000/3000
  std::filesystem::path model_path;  // Key.Net weights; empty: <DROPD_MODELS>/keynet/...
  KeyNetDetector::Options keynet;
  OrbDetector::Options orb;
  // keypoints.selection.*: how either detector picks its budget from its candidates; replaces the
  // detectors' own `selection` when they are made here, so both are selected alike.
  KeypointSelectionOptions selection;
  OrbDescriptorExtractor::Options descriptor;

  void Check() const;  // ConfigError "keypoints.*"
};

std::vector<std::string> KeypointDetectorNames();

// Throws ConfigError for an unknown detector name, ModelError if Key.Net's weights do not load.
std::unique_ptr<KeypointDetector> MakeKeypointDetector(const KeypointOptions& options);

}  // namespace dropd::perception
