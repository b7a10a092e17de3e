#include "dropd/perception/perception_factory.h"

#include <filesystem>

#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/sensor_depth_estimator.h"

namespace dropd::perception {
namespace {

std::filesystem::path ResolveModelsRoot(const std::string& models_root, const std::string& key,
                                        const std::string& model) {
  if (!models_root.empty()) return models_root;
  if (const auto root = ModelsRoot()) return *root;
  throw ConfigError(key, "'" + model +
                             "' is looked up in the models folder: set DROPD_MODELS "
                             "(e.g. ../shared/models) or give a model file path");
}

void CheckModelPath(const std::string& model, const std::string& key) {
  if (BackendKindForModel(model).empty()) {
    throw ConfigError(key, "'" + model + "' is neither a known model name nor a .onnx / .pt file");
  }
}

NetworkDepthEstimator::Options NetworkOptionsFor(const DepthEstimatorOptions& options) {
  NetworkDepthEstimator::Options net;
  if (options.model == "fastdepth") {
    net = FastDepthOptions(ResolveModelsRoot(options.models_root, "depth.model", options.model));
  } else if (options.preset == "fastdepth") {
    net = FastDepthOptions("");
    net.model_path = options.model;
  } else if (options.preset == "depth_anything_v2_metric") {
    net = DepthAnythingV2MetricOptions(options.model);
  } else if (options.preset == "unidepth_v2") {
    net = UniDepthV2Options(options.model);
  } else {
    net = options.network;
    net.model_path = options.model;
    if (net.name == "network") net.name = std::filesystem::path(options.model).stem().string();
  }
  if (options.model != "fastdepth") net.backend.kind = BackendKindForModel(options.model);
  net.backend.device = options.device;
  net.backend.num_threads = options.num_threads;
  net.backend.simplify_graph = options.simplify_graph;
  if (options.range) net.range = *options.range;
  return net;
}

}  // namespace

void DepthEstimatorOptions::Check() const {
  if (model.empty()) throw ConfigError("depth.model", "must not be empty");
  if (preset != "generic" && preset != "fastdepth" && preset != "depth_anything_v2_metric" &&
      preset != "unidepth_v2") {
    throw ConfigError("depth.preset",
                      "must be 'generic', 'fastdepth', 'depth_anything_v2_metric' "
                      "or 'unidepth_v2', got '" +
                          preset + "'");
  }
  if (model != "sensor" && model != "fastdepth") CheckModelPath(model, "depth.model");
  if (range) range->Check("depth");
  BackendOptions backend;
  backend.device = device;
  backend.num_threads = num_threads;
  backend.Check("depth.backend");
  scaling.Check();
}

void SegmenterOptions::Check() const {
  if (model.empty()) throw ConfigError("segmentation.model", "must not be empty");
  if (model != "yolo" && model != "selfie" && model != "none") {
    CheckModelPath(model, "segmentation.model");
  }
  BackendOptions backend;
  backend.device = device;
  backend.num_threads = num_threads;
  backend.Check("segmentation.backend");
}

std::unique_ptr<DepthEstimator> MakeDepthEstimator(const DepthEstimatorOptions& options) {
  options.Check();
  std::unique_ptr<DepthEstimator> estimator;
  if (options.model == "sensor") {
    SensorDepthEstimator::Options sensor;
    if (options.range) sensor.range = *options.range;
    estimator = std::make_unique<SensorDepthEstimator>(sensor);
  } else {
    estimator = std::make_unique<NetworkDepthEstimator>(NetworkOptionsFor(options));
  }
  if (options.scaling.strategy == "raw") return estimator;
  return std::make_unique<ScaledDepthEstimator>(std::move(estimator), options.scaling);
}

std::unique_ptr<InstanceSegmenter> MakeSegmenter(const SegmenterOptions& options) {
  options.Check();
  if (options.model == "none") return nullptr;
  if (options.model == "selfie") {
    SelfieSegmenterOptions selfie = options.selfie;
    const auto root = ResolveModelsRoot(options.models_root, "segmentation.model", options.model);
    selfie.model_path = (root / kSelfieModel).string();
    selfie.backend.kind = "opencv";
    selfie.backend.device = options.device;
    selfie.backend.num_threads = options.num_threads;
    selfie.backend.simplify_graph = options.simplify_graph;
    return std::make_unique<SelfieSegmenter>(selfie);
  }
  YoloSegmenterOptions yolo = options.yolo;
  if (options.model == "yolo") {
    const auto root = ResolveModelsRoot(options.models_root, "segmentation.model", options.model);
    yolo.model_path = (root / kYoloSegModel).string();
    yolo.backend.kind = "opencv";
  } else {
    yolo.model_path = options.model;
    yolo.backend.kind = BackendKindForModel(options.model);
  }
  yolo.backend.device = options.device;
  yolo.backend.num_threads = options.num_threads;
  yolo.backend.simplify_graph = options.simplify_graph;
  return std::make_unique<YoloSegmenter>(yolo);
}

}  // namespace dropd::perception
