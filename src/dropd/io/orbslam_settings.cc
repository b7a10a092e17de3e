#include "dropd/io/orbslam_settings.h"

#include <spdlog/spdlog.h>

#include <cmath>

#include "dropd/core/errors.h"
#include "dropd/core/yaml_reader.h"
#include "dropd/io/yaml_location.h"

namespace dropd::io {
namespace {

// Older ORB-SLAM2/3 settings files predate Camera.width/height; their cameras were all VGA.
constexpr int kDefaultWidth = 640;
constexpr int kDefaultHeight = 480;

PinholeCamera ReadCamera(const YamlReader& yaml) {
  if (yaml.Has("Camera.type")) {
    const std::string type = yaml.Get<std::string>("Camera.type");
    if (type != "PinHole") {
      ThrowConfigAt(yaml, "Camera.type",
                    "'" + type + "' is not supported; DropD reads PinHole cameras only");
    }
  }
  // v1.0 files name the first camera "Camera1."; older ones use "Camera.".
  const std::string prefix = yaml.Has("Camera1.fx") ? "Camera1." : "Camera.";
  Distortion d;
  yaml.Read(prefix + "k1", &d.k1);
  yaml.Read(prefix + "k2", &d.k2);
  yaml.Read(prefix + "p1", &d.p1);
  yaml.Read(prefix + "p2", &d.p2);
  yaml.Read(prefix + "k3", &d.k3);
  int width = kDefaultWidth;
  int height = kDefaultHeight;
  const bool has_width = yaml.Read("Camera.width", &width);
  const bool has_height = yaml.Read("Camera.height", &height);
  if (!has_width || !has_height) {
    spdlog::info("{}: no Camera.width/Camera.height, assuming {}x{}", yaml.source(), width, height);
  }
  // Sequential reads, so the first missing intrinsic in file order is the one reported.
  const double fx = yaml.Get<double>(prefix + "fx");
  const double fy = yaml.Get<double>(prefix + "fy");
  const double cx = yaml.Get<double>(prefix + "cx");
  const double cy = yaml.Get<double>(prefix + "cy");
  PinholeCamera camera(width, height, fx, fy, cx, cy, d);
  try {
    camera.Check();
  } catch (const ConfigError& e) {
    // Map PinholeCamera's "camera.<field>" back to the spelling used in this file.
    const std::string field = e.key().substr(e.key().find('.') + 1);
    const bool size_key = field == "width" || field == "height";
    ThrowConfigAt(yaml, (size_key ? "Camera." : prefix) + field, ConfigProblem(e));
  }
  return camera;
}

}  // namespace

OrbSlamSettings ReadOrbSlamSettings(const std::filesystem::path& path) {
  const YamlReader yaml = YamlReader::FromFile(path.string());
  OrbSlamSettings settings;
  settings.camera = ReadCamera(yaml);
  yaml.Read("Camera.fps", &settings.fps);
  if (!(settings.fps > 0.0) || !std::isfinite(settings.fps)) {
    ThrowConfigAt(yaml, "Camera.fps", "must be positive");
  }
  const std::string depth_key =
      yaml.Has("RGBD.DepthMapFactor") ? "RGBD.DepthMapFactor" : "DepthMapFactor";
  yaml.Read(depth_key, &settings.depth_factor);
  if (!(settings.depth_factor > 0.0) || !std::isfinite(settings.depth_factor)) {
    ThrowConfigAt(yaml, depth_key, "must be positive");
  }
  yaml.Read("ORBextractor.nFeatures", &settings.num_features);
  if (settings.num_features <= 0) ThrowConfigAt(yaml, "ORBextractor.nFeatures", "must be positive");
  spdlog::debug("{}: camera {}", path.string(), settings.camera.ToString());
  return settings;
}

}  // namespace dropd::io
