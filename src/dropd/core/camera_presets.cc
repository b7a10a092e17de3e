#include "dropd/core/camera_presets.h"

#include <utility>

#include "dropd/core/errors.h"

namespace dropd {
namespace {

constexpr int kTumWidth = 640;
constexpr int kTumHeight = 480;

const std::vector<std::pair<std::string, PinholeCamera>>& Presets() {
  static const std::vector<std::pair<std::string, PinholeCamera>> presets = {
      {"tum_fr1", PinholeCamera(kTumWidth, kTumHeight, 517.306408, 516.469215, 318.643040,
                                255.313989, {0.262383, -0.953104, -0.005358, 0.002628, 1.163314})},
      {"tum_fr2", PinholeCamera(kTumWidth, kTumHeight, 520.908620, 521.007327, 325.141442,
                                249.701764, {0.231222, -0.784899, -0.003257, -0.000105, 0.917205})},
      {"tum_fr3", PinholeCamera(kTumWidth, kTumHeight, 535.4, 539.2, 320.1, 247.6)},
      {"tum_ros_default", PinholeCamera(kTumWidth, kTumHeight, 525.0, 525.0, 319.5, 239.5)},
  };
  return presets;
}

}  // namespace

PinholeCamera CameraPreset(const std::string& name) {
  for (const auto& [preset_name, camera] : Presets()) {
    if (preset_name == name) return camera;
  }
  std::string known;
  for (const auto& n : CameraPresetNames()) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError("camera.preset", "unknown camera preset '" + name + "' (known: " + known + ")");
}

std::vector<std::string> CameraPresetNames() {
  std::vector<std::string> names;
  for (const auto& entry : Presets()) names.push_back(entry.first);
  return names;
}

std::string GuessTumPreset(const std::string& dataset_name) {
  if (dataset_name.find("freiburg1") != std::string::npos) return "tum_fr1";
  if (dataset_name.find("freiburg2") != std::string::npos) return "tum_fr2";
  if (dataset_name.find("freiburg3") != std::string::npos) return "tum_fr3";
  return "";
}

}  // namespace dropd
