#pragma once

// Reads the `slam:` block of a run config into the back end's options. Every key is documented in
// docs/configuration.md (section "SLAM back end"); absent keys keep their defaults.

#include <optional>
#include <string>

#include "dropd/core/yaml_reader.h"
#include "dropd/slam/loop_closer_options.h"
#include "dropd/slam/relocalizer.h"
#include "dropd/slam/system_options.h"

namespace dropd {

// `depth_prior_preset` (the command line's --depth-prior) replaces the file's slam.depth_prior;
// the file's slam.depth_noise keys override either preset the same way.
void ReadSlamOptions(const YamlReader& yaml, slam::SystemOptions* options,
                     const std::optional<std::string>& depth_prior_preset = std::nullopt);

}  // namespace dropd
