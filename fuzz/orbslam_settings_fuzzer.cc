// Fuzz target: ORB-SLAM3 settings files (io::ReadOrbSlamSettings, OpenCV-style YAML through
// YamlReader). Accepted settings must hold a valid camera and positive rates.

#include <cmath>

#include "dropd/io/orbslam_settings.h"
#include "fuzz/support/fuzz_harness.h"
#include "fuzz/support/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const dropd::fuzz::FuzzInputFile input("settings.yaml");
  dropd::fuzz::RunParser([&] {
    const dropd::io::OrbSlamSettings s =
        dropd::io::ReadOrbSlamSettings(input.Write(dropd::fuzz::AsText(data, size)));
    s.camera.Check();
    dropd::fuzz::FuzzRequire(s.fps > 0.0 && std::isfinite(s.fps), "accepted fps not positive");
    dropd::fuzz::FuzzRequire(s.depth_factor > 0.0 && std::isfinite(s.depth_factor),
                             "accepted depth factor not positive");
    dropd::fuzz::FuzzRequire(s.num_features > 0, "accepted feature count not positive");
  });
  return 0;
}
