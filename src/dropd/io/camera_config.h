#pragma once

// The camera block of DropD's YAML files (the run config and a dataset's calibration.yaml). It
// names the camera in one of three ways, exactly one of which may be used:
//   <prefix>.preset:   tum_fr1 | tum_fr2 | tum_fr3 | tum_ros_default (core/camera_presets.h)
//   <prefix>.settings: path of an ORB-SLAM3 settings file, relative to the YAML file's folder
//   <prefix>.width, height, fx, fy, cx, cy [, k1, k2, p1, p2, k3 (default 0)]
// See docs/configuration.md.

#include <optional>
#include <string>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/yaml_reader.h"

namespace dropd::io {

// nullopt when the document has none of the keys above. ConfigError naming the key and file:line
// for an unknown preset, a mix of styles, a missing intrinsic, a wrong type or an invalid value.
// Marks the keys it reads as used (for the config loader's unknown-key check).
std::optional<PinholeCamera> ReadCameraBlock(const YamlReader& yaml,
                                             const std::string& prefix = "camera");

}  // namespace dropd::io
