#pragma once

// The KITTI odometry pose format: one pose T_world_cam per line as the 12 numbers of its 3x4
// matrix [R | t], row-major. KITTI files carry no timestamps; they come from an optional times file
// (one number per line, as KITTI's times.txt) or default to the line index (0, 1, 2, ...).
// Rotation blocks are re-orthonormalised; one that is far from a rotation is rejected.

#include <filesystem>
#include <optional>

#include "dropd/io/trajectory.h"

namespace dropd::io {

// Throws InputError naming file and line for a wrong field count, a non-number, NaN/inf, a block
// that is not a rotation, a times file whose length differs from the pose count, or times that are
// not strictly increasing.
Trajectory ReadKittiTrajectory(const std::filesystem::path& poses_file,
                               const std::optional<std::filesystem::path>& times_file = {});

// Writes the poses (and the timestamps, when `times_file` is given) atomically.
void WriteKittiTrajectory(const std::filesystem::path& poses_file, const Trajectory& trajectory,
                          const std::optional<std::filesystem::path>& times_file = {});

}  // namespace dropd::io
