#pragma once

// Constants shared by the writer (map_serializer.cc) and the reader (map_loader.cc) of DropD map
// files; the layout itself is described in map_serializer.h.

#include <cstdint>
#include <limits>
#include <string_view>

namespace dropd::slam::map_file {

inline constexpr std::string_view kMagic = "DROPDMAP";
inline constexpr uint64_t kNoId = std::numeric_limits<uint64_t>::max();
inline constexpr std::size_t kMaxDepthSourceLength = 4096;
inline constexpr int kMaxPyramidLevels = 32;
// Minimum bytes per record, to bound counts read from the file before allocating.
inline constexpr std::size_t kFeatureBytes = 2 * 16 + 4 + 4 + 32 + 8 + 3 + 8 + 8;
inline constexpr std::size_t kKeyFrameBytes = 8 + 8 + 8 + 7 * 8 + 1 + 4 + 8 + 8 + 8;
inline constexpr std::size_t kPointBytes = 8 + 3 * 8 + 32 + 3 + 8 + 8;
inline constexpr std::size_t kObservationBytes = 8 + 4;

}  // namespace dropd::slam::map_file
