#pragma once

// Reads the camera from an ORB-SLAM3 settings file (OpenCV FileStorage YAML, "%YAML:1.0"), so a
// user's existing ORB-SLAM3 configs work unchanged. Both generations of the format are read:
//   old:  Camera.fx, Camera.fy, Camera.cx, Camera.cy, Camera.k1 .. Camera.k3, DepthMapFactor
//   v1.0: Camera1.fx .. Camera1.k3, RGBD.DepthMapFactor (with File.version: "1.0")
// plus Camera.type (only "PinHole"), Camera.width / Camera.height (640x480 when absent, as in older
// files), Camera.fps and ORBextractor.nFeatures. Other keys (Viewer.*, Stereo.*, ...) are ignored.

#include <filesystem>

#include "dropd/core/pinhole_camera.h"

namespace dropd::io {

struct OrbSlamSettings {
  PinholeCamera camera;
  double fps = 30.0;             // Camera.fps (Hz); default when the file has none
  double depth_factor = 5000.0;  // RGBD.DepthMapFactor or DepthMapFactor: raw / factor = metres
  int num_features = 1000;       // ORBextractor.nFeatures (ORB-SLAM3's TUM examples use 1000)
};

// InputError for a missing file or invalid YAML; ConfigError naming the key and file:line for a
// wrong type, an unsupported Camera.type, a missing intrinsic or an invalid value.
OrbSlamSettings ReadOrbSlamSettings(const std::filesystem::path& path);

}  // namespace dropd::io
