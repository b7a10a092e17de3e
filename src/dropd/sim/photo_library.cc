#include "dropd/sim/photo_library.h"

#include <opencv2/imgcodecs.hpp>

#include "dropd/core/errors.h"

namespace dropd::sim {

void PhotoLibrary::Options::Check() const {
  if (photo_dir.empty()) throw ConfigError("sim.photo_dir", "must name a folder of photos");
}

PhotoLibrary::PhotoLibrary(const Options& options) : options_(options) { options_.Check(); }

std::filesystem::path PhotoLibrary::PathOf(const std::string& name) const {
  return options_.photo_dir / name;
}

const cv::Mat& PhotoLibrary::Get(const std::string& name) {
  const auto cached = cache_.find(name);
  if (cached != cache_.end()) return cached->second;
  const std::filesystem::path path = PathOf(name);
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw InputError(path.string(), "photo '" + name +
                                        "' not found: install Debian package opencv-doc or point "
                                        "sim.photo_dir (--photo-dir) at a folder that holds it");
  }
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (image.empty()) throw InputError(path.string(), "photo '" + name + "' cannot be decoded");
  return cache_.emplace(name, std::move(image)).first->second;
}

}  // namespace dropd::sim
