#pragma once

// calibration.yaml: the intrinsics file a dataset folder may carry (DropD's synthetic sequences
// always write one). Format, documented in docs/configuration.md:
//   camera:            # a camera block, see camera_config.h
//     width: 640
//     height: 480
//     fx: 525.0
//     fy: 525.0
//     cx: 319.5
//     cy: 239.5
//     k1: 0.0          # k2, p1, p2, k3 likewise; optional, default 0
//   depth_factor: 5000 # optional: raw depth units per metre
//   fps: 30            # optional: nominal frame rate in Hz

#include <filesystem>

#include "dropd/core/pinhole_camera.h"

namespace dropd::io {

inline constexpr const char* kCalibrationFileName = "calibration.yaml";

// Reads the camera, and depth_factor / fps into the given pointers when the file has them (the
// pointers may be null; values are left untouched when the key is absent). InputError for a
// missing or invalid YAML file; ConfigError naming key and file:line for a missing camera block,
// a wrong type, a non-positive value or an unknown key.
PinholeCamera ReadCalibrationYaml(const std::filesystem::path& path, double* depth_factor = nullptr,
                                  double* fps = nullptr);

// Writes the same format atomically, with explicit intrinsics and all five distortion terms.
void WriteCalibrationYaml(const std::filesystem::path& path, const PinholeCamera& camera,
                          double depth_factor, double fps);

}  // namespace dropd::io
