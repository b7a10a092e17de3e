// Fuzz target: TUM trajectories (ground truth and estimates, io::ReadTumTrajectory). An accepted
// file must give finite poses with strictly increasing stamps, which the writer accepts in turn.

#include <cmath>

#include "dropd/io/tum_trajectory_io.h"
#include "fuzz/support/fuzz_harness.h"
#include "fuzz/support/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const dropd::fuzz::FuzzInputFile input("groundtruth.txt");
  static const dropd::fuzz::FuzzInputFile output("rewritten.txt");
  dropd::fuzz::RunParser([&] {
    const dropd::io::Trajectory t =
        dropd::io::ReadTumTrajectory(input.Write(dropd::fuzz::AsText(data, size)));
    dropd::fuzz::FuzzRequire(!t.empty(), "accepted trajectory is empty");
    for (std::size_t i = 0; i < t.size(); ++i) {
      dropd::fuzz::FuzzRequire(std::isfinite(t[i].timestamp) && t[i].T_world_cam.IsFinite(),
                               "accepted pose is not finite");
      dropd::fuzz::FuzzRequire(i == 0 || t[i].timestamp > t[i - 1].timestamp,
                               "accepted stamps are not strictly increasing");
    }
    dropd::io::WriteTumTrajectory(output.path(), t);
  });
  return 0;
}
