#include "dropd/io/calibration_yaml.h"

#include <cmath>
#include <sstream>

#include "dropd/core/errors.h"
#include "dropd/core/yaml_reader.h"
#include "dropd/io/atomic_file_writer.h"
#include "dropd/io/camera_config.h"
#include "dropd/io/text_fields.h"
#include "dropd/io/yaml_location.h"

namespace dropd::io {
namespace {

void ReadPositive(const YamlReader& yaml, const std::string& key, double* out) {
  double value = 0.0;
  if (!yaml.Read(key, &value)) return;
  if (!(value > 0.0) || !std::isfinite(value)) ThrowConfigAt(yaml, key, "must be positive");
  if (out != nullptr) *out = value;
}

}  // namespace

PinholeCamera ReadCalibrationYaml(const std::filesystem::path& path, double* depth_factor,
                                  double* fps) {
  const YamlReader yaml = YamlReader::FromFile(path.string());
  const auto camera = ReadCameraBlock(yaml, "camera");
  if (!camera) {
    throw ConfigError("camera", "missing in " + path.string() +
                                    " (needs camera.width, height, fx, fy, cx, cy or a preset)");
  }
  ReadPositive(yaml, "depth_factor", depth_factor);
  ReadPositive(yaml, "fps", fps);
  const auto unused = yaml.UnusedKeys();
  if (!unused.empty()) {
    ThrowConfigAt(yaml, unused.front(),
                  "unknown key (calibration.yaml knows camera.*, depth_factor and fps)");
  }
  return *camera;
}

void WriteCalibrationYaml(const std::filesystem::path& path, const PinholeCamera& camera,
                          double depth_factor, double fps) {
  camera.Check();
  if (!(depth_factor > 0.0) || !(fps > 0.0)) {
    throw ConfigError("depth_factor",
                      "depth_factor and fps must be positive to write " + path.string());
  }
  const auto number = [](double v) { return FormatDouble(v, 1); };
  const Distortion& d = camera.distortion();
  std::ostringstream text;
  text << "# DropD camera calibration (format: docs/configuration.md)\n"
       << "camera:\n"
       << "  width: " << camera.width() << "\n"
       << "  height: " << camera.height() << "\n"
       << "  fx: " << number(camera.fx()) << "\n"
       << "  fy: " << number(camera.fy()) << "\n"
       << "  cx: " << number(camera.cx()) << "\n"
       << "  cy: " << number(camera.cy()) << "\n"
       << "  k1: " << number(d.k1) << "\n"
       << "  k2: " << number(d.k2) << "\n"
       << "  p1: " << number(d.p1) << "\n"
       << "  p2: " << number(d.p2) << "\n"
       << "  k3: " << number(d.k3) << "\n"
       << "depth_factor: " << number(depth_factor) << "\n"
       << "fps: " << number(fps) << "\n";
  WriteFileAtomically(path, text.str());
}

}  // namespace dropd::io
