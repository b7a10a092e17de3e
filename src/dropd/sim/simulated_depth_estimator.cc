#include "dropd/sim/simulated_depth_estimator.h"

#include "dropd/core/errors.h"

namespace dropd::sim {
namespace {
constexpr const char* kDefaultPreset = "dav2";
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
  return model_.Apply(frame.depth, frame.index);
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
