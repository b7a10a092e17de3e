#pragma once

// The TUM RGB-D trajectory format, one pose T_world_cam per line:
//   timestamp tx ty tz qx qy qz qw
// with '#' comment lines and blank lines allowed. Fields may be separated by spaces, tabs or commas
// (as TUM's evaluate_ate.py accepts). Reading is strict: a wrong field count, a non-number, NaN or
// infinity, a zero quaternion, or a timestamp before the previous one throws InputError naming file
// and line. Quaternions are normalised on read. A timestamp equal to the previous one is accepted
// with a warning and its pose replaces the earlier one (the later pose wins, as in TUM's
// evaluate_ate.py), so the result is strictly increasing.

#include <filesystem>

#include "dropd/io/trajectory.h"

namespace dropd::io {

Trajectory ReadTumTrajectory(const std::filesystem::path& path);

// Writes atomically (AtomicFileWriter) with a '#' header line; every number gets at least six
// decimals and as many more as needed to read back bit-identical. Throws InputError if a pose is
// not finite or the timestamps are not strictly increasing (the reader would reject the file).
void WriteTumTrajectory(const std::filesystem::path& path, const Trajectory& trajectory);

}  // namespace dropd::io
