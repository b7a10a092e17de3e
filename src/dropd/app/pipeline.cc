#include "dropd/app/pipeline.h"

#include "dropd/core/errors.h"

namespace dropd::app {

Pipeline::Pipeline(const RunConfig& config) {
  if (config.dataset.empty()) throw ConfigError("dataset.source", "no input given (use --dataset)");
  reader_ = io::OpenSequence(config.dataset, config.sequence);
  PinholeCamera camera;
  if (config.camera) {
    camera = *config.camera;
  } else if (auto own = reader_->Camera()) {
    camera = *own;
  } else {
    throw ConfigError("camera", "'" + config.dataset +
                                    "' has no calibration: give camera.preset, camera.settings or "
                                    "the intrinsics in the config (docs/configuration.md)");
  }
  InputTraits input;
  input.name = config.dataset;
  input.has_depth = reader_->HasDepth();
  input.has_instance_masks = reader_->HasInstanceMasks();
  tracking_ = std::make_unique<TrackingPipeline>(config, camera, input);
}

}  // namespace dropd::app
