#pragma once

// Reads the perception and front-end blocks of a run config: `depth`, `keypoints`,
// `segmentation`, `masking` and `frontend` (docs/configuration.md).

#include "dropd/system/run_config.h"
#include "dropd/core/yaml_reader.h"

namespace dropd {

void ReadPerceptionOptions(const YamlReader& yaml, RunConfig* config);

}  // namespace dropd
