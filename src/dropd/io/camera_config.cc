#include "dropd/io/camera_config.h"

#include <filesystem>

#include "dropd/core/camera_presets.h"
#include "dropd/core/errors.h"
#include "dropd/io/orbslam_settings.h"
#include "dropd/io/yaml_location.h"

namespace dropd::io {
namespace {

const char* const kIntrinsics[] = {"width", "height", "fx", "fy", "cx", "cy"};
const char* const kDistortion[] = {"k1", "k2", "p1", "p2", "k3"};

bool HasExplicitKeys(const YamlReader& yaml, const std::string& prefix) {
  for (const char* name : kIntrinsics) {
    if (yaml.Has(prefix + "." + name)) return true;
  }
  for (const char* name : kDistortion) {
    if (yaml.Has(prefix + "." + name)) return true;
  }
  return false;
}

PinholeCamera ReadExplicit(const YamlReader& yaml, const std::string& prefix) {
  const auto key = [&](const char* name) { return prefix + "." + name; };
  Distortion d;
  yaml.Read(key("k1"), &d.k1);
  yaml.Read(key("k2"), &d.k2);
  yaml.Read(key("p1"), &d.p1);
  yaml.Read(key("p2"), &d.p2);
  yaml.Read(key("k3"), &d.k3);
  // Read in document order (not as constructor arguments, whose order is unspecified) so the
  // first missing key is the one reported.
  const int width = yaml.Get<int>(key("width"));
  const int height = yaml.Get<int>(key("height"));
  const double fx = yaml.Get<double>(key("fx"));
  const double fy = yaml.Get<double>(key("fy"));
  const double cx = yaml.Get<double>(key("cx"));
  const double cy = yaml.Get<double>(key("cy"));
  return PinholeCamera(width, height, fx, fy, cx, cy, d);
}

PinholeCamera ReadPreset(const YamlReader& yaml, const std::string& key) {
  const std::string name = yaml.Get<std::string>(key);
  try {
    return CameraPreset(name);
  } catch (const ConfigError& e) {
    ThrowConfigAt(yaml, key, ConfigProblem(e));
  }
}

PinholeCamera ReadSettings(const YamlReader& yaml, const std::string& key) {
  std::filesystem::path path(yaml.Get<std::string>(key));
  if (path.is_relative()) path = std::filesystem::path(yaml.source()).parent_path() / path;
  return ReadOrbSlamSettings(path).camera;
}

}  // namespace

std::optional<PinholeCamera> ReadCameraBlock(const YamlReader& yaml, const std::string& prefix) {
  const std::string preset_key = prefix + ".preset";
  const std::string settings_key = prefix + ".settings";
  const int styles = static_cast<int>(yaml.Has(preset_key)) +
                     static_cast<int>(yaml.Has(settings_key)) +
                     static_cast<int>(HasExplicitKeys(yaml, prefix));
  if (styles == 0) return std::nullopt;
  if (styles > 1) {
    ThrowConfigAt(yaml, prefix, "give exactly one of 'preset', 'settings' or explicit intrinsics");
  }
  PinholeCamera camera;
  if (yaml.Has(preset_key)) {
    camera = ReadPreset(yaml, preset_key);
  } else if (yaml.Has(settings_key)) {
    camera = ReadSettings(yaml, settings_key);
  } else {
    camera = ReadExplicit(yaml, prefix);
  }
  try {
    camera.Check();
  } catch (const ConfigError& e) {
    // PinholeCamera names its fields "camera.<field>"; report them under this block's prefix.
    std::string key = e.key();
    if (key.rfind("camera.", 0) == 0) key = prefix + key.substr(std::string("camera").size());
    ThrowConfigAt(yaml, key, ConfigProblem(e));
  }
  return camera;
}

}  // namespace dropd::io
