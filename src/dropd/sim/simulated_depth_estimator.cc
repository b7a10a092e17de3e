#include "dropd/sim/simulated_depth_estimator.h"

#include <opencv2/imgcodecs.hpp>

#include <filesystem>

#include "dropd/core/errors.h"

namespace dropd::sim {
namespace {
constexpr const char* kDefaultPreset = "dav2";

// The photo mask of a frame of a synthetic sequence, empty if the sequence has none.
cv::Mat ReadPhotoMask(const std::string& image_path) {
  if (image_path.empty()) return {};
  const std::filesystem::path image(image_path);
  const std::filesystem::path folder = image.parent_path().parent_path() / "photo";
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) return {};
  const std::filesystem::path path = folder / image.filename();
  cv::Mat mask = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (mask.empty()) throw InputError(path.string(), "photo mask missing or unreadable");
  return mask;
}
}  // namespace

SimulatedDepthEstimator::SimulatedDepthEstimator(std::string name,
                                                 const DepthErrorModel::Options& options,
                                                 std::uint64_t seed)
    : name_(std::move(name)), model_(options, seed) {}

cv::Mat SimulatedDepthEstimator::Estimate(const io::InputFrame& frame) {
  if (!frame.has_depth()) {
    throw InputError(frame.image_path,
                     "simulated depth needs ground-truth depth (a synthetic or "
                     "RGB-D sequence); this frame has none");
  }
  if (!frame.image.empty() && frame.image.size() != frame.depth.size()) {
    throw InputError(frame.image_path, "depth map size differs from the image size");
  }
  if (model_.options().texture_depth_gain == 0.0) return model_.Apply(frame.depth, frame.index);
  return model_.Apply(frame.depth, frame.index, frame.image, ReadPhotoMask(frame.image_path));
}

std::unique_ptr<perception::DepthEstimator> MakeSimulatedDepthEstimator(
    const std::string& preset, std::uint64_t seed, const YamlReader* overrides) {
  const std::string name = preset.empty() ? kDefaultPreset : preset;
  DepthErrorModel::Options options = DepthErrorModel::Preset(name);
  std::string label = "simulated:" + name;
  if (overrides != nullptr) {
    options = DepthErrorModel::FromYaml(*overrides, "depth_error.", options);
    label += "+custom";
  }
  return std::make_unique<SimulatedDepthEstimator>(label, options, seed);
}

}  // namespace dropd::sim
