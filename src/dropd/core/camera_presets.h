#pragma once

// Calibrations of well-known datasets, so users can name a camera instead of typing it.
// TUM RGB-D values are those published with the benchmark (Sturm et al. 2012).

#include <string>
#include <vector>

#include "dropd/core/pinhole_camera.h"

namespace dropd {

// Names: "tum_fr1", "tum_fr2", "tum_fr3", "tum_ros_default". Throws ConfigError for unknown names.
PinholeCamera CameraPreset(const std::string& name);
std::vector<std::string> CameraPresetNames();

// Guesses the TUM preset from a dataset folder name ("rgbd_dataset_freiburg1_xyz" -> "tum_fr1");
// returns an empty string when the name does not contain freiburg1/2/3.
std::string GuessTumPreset(const std::string& dataset_name);

}  // namespace dropd
