#pragma once

// Reads the `slam:` block of a run config into the back end's options. Every key is documented in
// docs/configuration.md (section "SLAM back end"); absent keys keep their defaults.

#include "dropd/core/yaml_reader.h"
#include "dropd/slam/loop_closer_options.h"
#include "dropd/slam/relocalizer.h"
#include "dropd/slam/system_options.h"

namespace dropd {

void ReadSlamOptions(const YamlReader& yaml, slam::SystemOptions* options);

}  // namespace dropd
