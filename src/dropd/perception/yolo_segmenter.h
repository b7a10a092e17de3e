#pragma once

// Instance segmentation with YOLOv8/YOLO11 "-seg" models (COCO, person = 0; the generations share
// one head layout, yolo_model_family.h names which one a file is). Supports both export
// layouts by inspecting the model's shapes: DropD's TFLite-converted ONNX (input [1,H,W,3] NHWC,
// boxes normalised to [0,1], prototypes [1,H/4,W/4,32]) and the standard Ultralytics
// ONNX/TorchScript export (input [1,3,H,W], boxes in network pixels, prototypes [1,32,H/4,W/4]).
// The network size is read from the model, so resized copies (scripts/resize_yolo_onnx.py, e.g.
// 320x320 for speed) work unchanged; input_width/height ask for another size, for which DropD's
// ONNX is rewritten in memory (yolo_resizer.h). Images are letterboxed, detections filtered by
// class score and per-class NMS.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dropd/perception/inference_backend.h"
#include "dropd/perception/instance_segmenter.h"
#include "dropd/perception/onnx_model_info.h"
#include "dropd/perception/yolo_decoder.h"
#include "dropd/perception/yolo_model_family.h"

namespace dropd::perception {

struct YoloSegmenterOptions {
  std::string model_path;
  BackendOptions backend;
  // Network input size; 0 = from the model. A model without static shapes (TorchScript) runs at
  // this size; DropD's NHWC ONNX (its size baked into constants) is rewritten in memory for it
  // (yolo_resizer.h), e.g. 320x256 runs ~4x faster than the shipped 640x640. Multiples of 32.
  int input_width = 0;
  int input_height = 0;
  int num_classes = 80;  // COCO
  // "auto" (NHWC export -> normalised, NCHW -> pixels), "normalized" or "pixels".
  std::string box_units = "auto";
  float score_threshold = 0.25f;  // Ultralytics' default confidence for prediction
  float iou_threshold = 0.7f;     // Ultralytics' default NMS IoU for prediction
  int max_detections = 100;
  float mask_threshold = 0.5f;  // on the mask probability
  bool class_agnostic_nms = false;
  // Only these COCO ids are decoded (empty = all); restricting to the dynamic classes saves time.
  std::vector<int> classes;
  double pad_value = 114.0;  // letterbox border grey, as in Ultralytics training

  // Throws ConfigError naming "segmentation.<key>".
  void Check() const;
};

class YoloSegmenter : public InstanceSegmenter {
 public:
  using Options = YoloSegmenterOptions;

  // Loads the model and derives the head layout from its shapes (ModelError if they do not fit).
  explicit YoloSegmenter(Options options);
  ~YoloSegmenter() override;

  // Throws InputError for an empty or non-BGR image.
  std::vector<Instance> Segment(const io::InputFrame& frame) override;
  std::string Name() const override { return "yolo"; }

  const YoloHeadLayout& layout() const { return layout_; }
  const YoloModelFamily& family() const { return family_; }

 private:
  // Loads the network, resized in memory when asked (see the .cc); returns the ONNX file's parsed
  // header when it had to read it to decide, so the caller does not parse the file again.
  std::optional<OnnxModelInfo> LoadModel();
  void InspectInput();
  void InspectOutputs(const std::vector<cv::Mat>& outputs);
  std::vector<cv::Mat> RunNetwork(const cv::Mat& bgr, const Letterbox& box);

  Options options_;
  std::unique_ptr<InferenceBackend> backend_;
  YoloHeadLayout layout_;
  YoloModelFamily family_;
  bool input_nhwc_ = false;
  int predictions_output_ = 0;
  int protos_output_ = 1;
  YoloDecodeOptions decode_;
};

}  // namespace dropd::perception
