// Fuzz target: a dataset's calibration.yaml (io::ReadCalibrationYaml, which reads the camera block
// through io::ReadCameraBlock and YamlReader). An accepted camera must pass its own Check().

#include <cmath>

#include "dropd/io/calibration_yaml.h"
#include "fuzz/support/fuzz_harness.h"
#include "fuzz/support/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const dropd::fuzz::FuzzInputFile input("calibration.yaml");
  dropd::fuzz::RunParser([&] {
    double depth_factor = 5000.0;
    double fps = 30.0;
    const dropd::PinholeCamera camera = dropd::io::ReadCalibrationYaml(
        input.Write(dropd::fuzz::AsText(data, size)), &depth_factor, &fps);
    camera.Check();  // a ConfigError here would be a rejection the reader failed to make
    dropd::fuzz::FuzzRequire(depth_factor > 0.0 && std::isfinite(depth_factor),
                             "accepted depth_factor is not positive");
    dropd::fuzz::FuzzRequire(fps > 0.0 && std::isfinite(fps), "accepted fps is not positive");
  });
  return 0;
}
