#pragma once

// Builds the depth and segmentation modules from their configuration. Model names select the
// models DropD knows ("fastdepth", "yolo", "selfie", under the models root = DROPD_MODELS unless
// models_root says otherwise); any other value is a model file (.onnx -> OpenCV DNN, .pt ->
// libtorch) described by the adapter options. The keypoint factory lives next to the detectors.

#include <memory>
#include <optional>
#include <string>

#include "dropd/perception/depth_estimator.h"
#include "dropd/perception/depth_range.h"
#include "dropd/perception/instance_segmenter.h"
#include "dropd/perception/network_depth_estimator.h"
#include "dropd/perception/scaled_depth_estimator.h"
#include "dropd/perception/selfie_segmenter.h"
#include "dropd/perception/yolo_segmenter.h"

namespace dropd::perception {

struct DepthEstimatorOptions {
  // depth.model: "sensor", "fastdepth", or a path to a .onnx / .pt depth network.
  std::string model = "fastdepth";
  // depth.preset, for a model path: "generic" (use `network` as given), "fastdepth",
  // "depth_anything_v2_metric" or "unidepth_v2" (see network_depth_estimator.h).
  std::string preset = "generic";
  std::string models_root;                 // empty: DROPD_MODELS
  NetworkDepthEstimator::Options network;  // depth.input_width, depth.layout, ... ("generic")
  // depth.d_min / depth.d_max / depth.range_mode; unset keeps the model's own defaults.
  std::optional<DepthRangeOptions> range;
  std::string device = "cpu";             // depth.backend.device
  int num_threads = 0;                    // depth.backend.num_threads (0 = library default)
  bool simplify_graph = true;             // depth.backend.simplify_graph (OpenCV DNN only)
  ScaledDepthEstimator::Options scaling;  // depth.scaling, depth.global_scale

  // Throws ConfigError naming "depth.<key>".
  void Check() const;
};

struct SegmenterOptions {
  // segmentation.model: "yolo", "selfie", "none", or a path to a YOLO-seg .onnx / .pt.
  std::string model = "yolo";
  std::string models_root;        // empty: DROPD_MODELS
  YoloSegmenterOptions yolo;      // segmentation.score_threshold, ... (model_path filled here)
  SelfieSegmenterOptions selfie;  // segmentation.mask_threshold, ...
  std::string device = "cpu";     // segmentation.backend.device
  int num_threads = 0;            // segmentation.backend.num_threads
  bool simplify_graph = true;     // segmentation.backend.simplify_graph (OpenCV DNN only)

  // Throws ConfigError naming "segmentation.<key>".
  void Check() const;
};

// Throws ConfigError for bad options, ModelError for unusable model files.
std::unique_ptr<DepthEstimator> MakeDepthEstimator(const DepthEstimatorOptions& options);
// nullptr for "none".
std::unique_ptr<InstanceSegmenter> MakeSegmenter(const SegmenterOptions& options);

}  // namespace dropd::perception
