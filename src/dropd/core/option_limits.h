#pragma once

// Upper bounds shared by the thread-count and size options of every component. Counts far above
// them only cost memory and context switches, and huge ones crash the libraries underneath (TBB
// in cv::setNumThreads, std::thread creation, tensor allocation), so they are config errors with
// the key named instead.

#include <string>

#include "dropd/core/errors.h"

namespace dropd {

inline constexpr int kMaxThreads = 64;             // any *.num_threads
inline constexpr int kMaxNetworkInputSide = 8192;  // network input width / height / short side
inline constexpr int kMaxFeatureBudget = 100000;   // keypoints per frame
inline constexpr int kMaxPyramidLevels = 32;       // keypoint pyramid levels
inline constexpr int kMaxDilationRadiusPx = 1024;  // mask dilation

// ConfigError naming `key` unless low <= value <= high.
inline void CheckIntRange(const std::string& key, int value, int low, int high) {
  if (value < low || value > high) {
    throw ConfigError(key, "must be in [" + std::to_string(low) + ", " + std::to_string(high) +
                               "], got " + std::to_string(value));
  }
}

// Thread counts: at least `min_threads` (0 where 0 means sequential or the library default).
inline void CheckThreadCount(const std::string& key, int value, int min_threads) {
  CheckIntRange(key, value, min_threads, kMaxThreads);
}

}  // namespace dropd
