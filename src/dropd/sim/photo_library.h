#pragma once

// Real photographs used as textures (posters, pictures, a screen, a window view). Procedural
// textures have no semantic content, so a depth network cannot be fooled by them the way it is by a
// photograph of a scene hanging on a wall; photos close that gap. The photos are never part of the
// repository: they are read at run time from a folder, by default the example images of Debian's
// opencv-doc package (docs/simulator.md lists the ones the scenarios use).

#include <opencv2/core.hpp>

#include <filesystem>
#include <map>
#include <string>

namespace dropd::sim {

inline constexpr const char* kDefaultPhotoDir = "/usr/share/doc/opencv-doc/examples/data";

class PhotoLibrary {
 public:
  struct Options {
    std::filesystem::path photo_dir = kDefaultPhotoDir;  // sim.photo_dir: where photos are read

    // ConfigError naming "sim.photo_dir".
    void Check() const;
  };

  explicit PhotoLibrary(const Options& options);

  // The photo `name` (a file in photo_dir; "name.gz" is not supported), CV_8UC3 BGR. Decoded once
  // and cached. InputError naming the file if it is missing or cannot be decoded.
  const cv::Mat& Get(const std::string& name);
  std::filesystem::path PathOf(const std::string& name) const;

 private:
  Options options_;
  std::map<std::string, cv::Mat> cache_;
};

}  // namespace dropd::sim
