#include "dropd/system/camera_source.h"

#include <filesystem>

#include "dropd/core/camera_presets.h"
#include "dropd/core/errors.h"
#include "dropd/core/regular_file.h"
#include "dropd/core/yaml_reader.h"
#include "dropd/io/camera_config.h"
#include "dropd/io/orbslam_settings.h"

namespace dropd {
namespace {

bool LooksLikeFile(const std::string& spec) {
  return spec.find('/') != std::string::npos || spec.find('.') != std::string::npos;
}

// ORB-SLAM3 settings start with OpenCV's "%YAML:1.0" directive, which yaml-cpp rejects; they are
// recognised by their Camera.fx / Camera1.fx keys instead of by parsing them as DropD YAML first.
bool IsOrbSlamSettings(const std::filesystem::path& path) {
  const std::string text = ReadRegularFile(path, kMaxConfigFileBytes);
  return text.rfind("%YAML:1.0", 0) == 0 || text.find("Camera.fx") != std::string::npos ||
         text.find("Camera1.fx") != std::string::npos;
}

}  // namespace

PinholeCamera LoadCamera(const std::string& spec) {
  if (spec.empty()) throw ConfigError("camera", "empty camera: give a preset name or a YAML file");
  if (!LooksLikeFile(spec)) return CameraPreset(spec);
  if (IsOrbSlamSettings(spec)) return io::ReadOrbSlamSettings(spec).camera;
  const YamlReader yaml = YamlReader::FromFile(spec);
  auto camera = io::ReadCameraBlock(yaml, "camera");
  if (!camera) {
    throw InputError(spec,
                     "has no camera block (camera.preset, camera.settings or camera.fx ...) "
                     "and is not an ORB-SLAM3 settings file");
  }
  return *camera;
}

}  // namespace dropd
