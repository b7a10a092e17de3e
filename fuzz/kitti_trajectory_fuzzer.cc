// Fuzz target: KITTI pose files with an optional times file (io::ReadKittiTrajectory). The input
// is the poses file; when it holds a NUL byte, what follows the first NUL is the times file.

#include <cmath>

#include "dropd/io/kitti_trajectory_io.h"
#include "fuzz/support/fuzz_harness.h"
#include "fuzz/support/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const dropd::fuzz::FuzzInputFile poses_file("poses.txt");
  static const dropd::fuzz::FuzzInputFile times_file("times.txt");
  const std::string_view text = dropd::fuzz::AsText(data, size);
  const std::size_t split = text.find('\0');
  dropd::fuzz::RunParser([&] {
    poses_file.Write(text.substr(0, split));
    std::optional<std::filesystem::path> times;
    if (split != std::string_view::npos) times = times_file.Write(text.substr(split + 1));
    const dropd::io::Trajectory t = dropd::io::ReadKittiTrajectory(poses_file.path(), times);
    for (std::size_t i = 0; i < t.size(); ++i) {
      dropd::fuzz::FuzzRequire(std::isfinite(t[i].timestamp) && t[i].T_world_cam.IsFinite(),
                               "accepted pose is not finite");
      dropd::fuzz::FuzzRequire(i == 0 || t[i].timestamp > t[i - 1].timestamp,
                               "accepted stamps are not strictly increasing");
    }
  });
  return 0;
}
