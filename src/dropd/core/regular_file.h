#pragma once

// Defensive opening of user-given input files. A path such as /dev/zero, a FIFO or a folder would
// make a stream reader block or read forever (or silently read nothing), so every input file is
// first checked to be a regular file of bounded size; the limits are per kind of file and far
// above anything DropD writes itself.

#include <cstdint>
#include <filesystem>
#include <string>

namespace dropd {

// YAML configs and calibration files.
inline constexpr std::uintmax_t kMaxConfigFileBytes = std::uintmax_t{16} << 20;
// Text lists and trajectories (rgb.txt, groundtruth.txt, CameraTrajectory.txt, ...).
inline constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t{1} << 30;
// JSON written by runs (metrics.json, summary.json).
inline constexpr std::uintmax_t kMaxJsonFileBytes = std::uintmax_t{256} << 20;

// InputError naming `path` unless it exists, is a regular file (after following links) and holds
// at most `max_bytes`: "file not found", "is a folder, expected a file", "is not a regular file"
// or "is N bytes, more than the M allowed". Returns the size.
std::uintmax_t CheckRegularFile(const std::filesystem::path& path, std::uintmax_t max_bytes);

// The whole file after CheckRegularFile; never reads more than `max_bytes` even if the file grows
// while it is read. InputError if it cannot be opened.
std::string ReadRegularFile(const std::filesystem::path& path, std::uintmax_t max_bytes);

}  // namespace dropd
