#pragma once

// Turns one string into a camera, the way library users (dropd::System, the Python module) name
// it: a preset ("tum_fr1", core/camera_presets.h), or a YAML file holding either a DropD camera
// block (`camera:` with preset / settings / intrinsics, e.g. a synthetic sequence's
// calibration.yaml) or an ORB-SLAM3 settings file. One function so both front doors accept the
// same spellings as `dropd run --camera` and the config's camera.* keys.

#include <string>

#include "dropd/core/pinhole_camera.h"

namespace dropd {

// ConfigError for an unknown preset or an invalid camera block, InputError for a missing or
// unreadable file.
PinholeCamera LoadCamera(const std::string& preset_or_file);

}  // namespace dropd
