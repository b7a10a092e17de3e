#include "dropd/perception/yolo_segmenter.h"

#include <spdlog/spdlog.h>

#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"
#include "dropd/core/stopwatch.h"
#include "dropd/perception/coco_classes.h"
#include "dropd/perception/letterbox.h"
#include "dropd/perception/onnx_model_info.h"
#include "dropd/perception/opencv_dnn_backend.h"
#include "dropd/perception/tensor_utils.h"
#include "dropd/perception/yolo_resizer.h"

namespace dropd::perception {
namespace {
constexpr int kBoxChannels = 4;
constexpr int kProtoStride = 4;  // prototypes are at 1/4 of the network resolution
constexpr int kImageChannels = 3;
}  // namespace

void YoloSegmenterOptions::Check() const {
  if (model_path.empty()) throw ConfigError("segmentation.model", "a model path is required");
  backend.Check("segmentation.backend");
  if (input_width < 0 || input_height < 0 || (input_width == 0) != (input_height == 0)) {
    throw ConfigError("segmentation.input_width",
                      "input_width/input_height must both be > 0, or "
                      "both 0 to take them from the model");
  }
  CheckIntRange("segmentation.input_width", input_width, 0, kMaxNetworkInputSide);
  CheckIntRange("segmentation.input_height", input_height, 0, kMaxNetworkInputSide);
  if (num_classes < 1) throw ConfigError("segmentation.num_classes", "must be >= 1");
  if (box_units != "auto" && box_units != "normalized" && box_units != "pixels") {
    throw ConfigError("segmentation.box_units", "must be 'auto', 'normalized' or 'pixels'");
  }
  if (!(score_threshold > 0.0f && score_threshold < 1.0f)) {
    throw ConfigError("segmentation.score_threshold", "must be in (0, 1)");
  }
  if (!(iou_threshold > 0.0f && iou_threshold <= 1.0f)) {
    throw ConfigError("segmentation.iou_threshold", "must be in (0, 1]");
  }
  if (max_detections < 1) throw ConfigError("segmentation.max_detections", "must be >= 1");
  if (!(mask_threshold > 0.0f && mask_threshold < 1.0f)) {
    throw ConfigError("segmentation.mask_threshold", "must be in (0, 1)");
  }
  for (int id : classes) {
    if (id < 0 || id >= num_classes) {
      throw ConfigError("segmentation.classes", "class id " + std::to_string(id) + " out of range");
    }
  }
}

YoloSegmenter::YoloSegmenter(Options options) : options_(std::move(options)) {
  options_.Check();
  backend_ = MakeInferenceBackend(options_.backend);
  std::optional<OnnxModelInfo> info = LoadModel();
  // Only ONNX files carry exporter metadata; TorchScript files are named by their file name.
  if (!info && backend_->Name() == "opencv") info = ReadOnnxModelInfo(options_.model_path);
  family_ = IdentifyYoloModel(options_.model_path,
                              info ? info->metadata : std::map<std::string, std::string>{});
  CheckYoloSegmentationTask(options_.model_path, family_);
  InspectInput();
  layout_.num_classes = options_.num_classes;
  decode_.score_threshold = options_.score_threshold;
  decode_.iou_threshold = options_.iou_threshold;
  decode_.max_detections = options_.max_detections;
  decode_.mask_threshold = options_.mask_threshold;
  decode_.class_agnostic_nms = options_.class_agnostic_nms;
  if (!options_.classes.empty()) {
    decode_.class_enabled.assign(options_.num_classes, false);
    for (int id : options_.classes) decode_.class_enabled[id] = true;
  }
  // Running a blank image validates that the runtime executes the graph and fixes output shapes.
  const cv::Size size = layout_.network_size;
  const cv::Mat blank(size, CV_8UC3, cv::Scalar::all(options_.pad_value));
  InspectOutputs(RunNetwork(blank, ComputeLetterbox(size, size)));
  spdlog::info(
      "segmentation 'yolo': {} ({}, named by {}) via {}, input {}x{} {}, {} anchors, {} classes, "
      "boxes {}",
      options_.model_path, family_.name, family_.source, backend_->Name(), size.width, size.height,
      input_nhwc_ ? "nhwc" : "nchw", layout_.num_anchors, layout_.num_classes,
      layout_.boxes_normalized ? "normalised" : "in pixels");
}

YoloSegmenter::~YoloSegmenter() = default;

// segmentation.input_width/height name the network size. A TorchScript model takes it as it is;
// an ONNX file with its size baked in (DropD's YOLOv8n-seg at 640x640) is rewritten in memory for
// the requested size, so no resized copy has to be prepared by hand.
std::optional<OnnxModelInfo> YoloSegmenter::LoadModel() {
  const std::string& path = options_.model_path;
  auto* dnn = dynamic_cast<OpencvDnnBackend*>(backend_.get());
  const cv::Size wanted(options_.input_width, options_.input_height);
  if (dnn == nullptr || wanted.width == 0) {
    backend_->Load(path);
    return std::nullopt;
  }
  OnnxModelInfo info = ReadOnnxModelInfo(path);
  const auto& s = info.inputs.size() == 1 ? info.inputs[0].shape : std::vector<int64_t>{};
  const bool nhwc = s.size() == 4 && s[3] == kImageChannels;
  const cv::Size declared = s.size() != 4 ? cv::Size()
                            : nhwc        ? cv::Size(static_cast<int>(s[2]), static_cast<int>(s[1]))
                                   : cv::Size(static_cast<int>(s[3]), static_cast<int>(s[2]));
  if (declared.width <= 0 || declared.height <= 0 || declared == wanted) {
    backend_->Load(path);  // dynamic input (sized in InspectInput) or already the wanted size
    return info;
  }
  const Stopwatch timer;
  YoloResizeOptions resize;
  resize.width = wanted.width;
  resize.height = wanted.height;
  resize.Check("segmentation.input_width", "segmentation.input_height");
  const YoloResizeResult resized = YoloResizer(resize).ResizeFile(path);
  const double rewrite_ms = timer.ElapsedMs();
  dnn->LoadFromMemory(path, resized.model);
  spdlog::info(
      "segmentation 'yolo': rewrote {} in memory for segmentation.input_width/height: {} "
      "({:.0f} ms)",
      path, resized.Summary(), rewrite_ms);
  return info;
}

void YoloSegmenter::InspectInput() {
  const auto inputs = backend_->Inputs();
  const std::string& path = options_.model_path;
  if (inputs.size() != 1) throw ModelError(path, "a YOLO-seg model takes exactly one image input");
  const auto& s = inputs[0].shape;
  cv::Size size(options_.input_width, options_.input_height);
  if (!s.empty()) {
    if (s.size() != 4) throw ModelError(path, "input " + inputs[0].ToString() + " is not 4-d");
    if (s[3] == kImageChannels && s[1] != kImageChannels) {
      input_nhwc_ = true;
      size = cv::Size(static_cast<int>(s[2]), static_cast<int>(s[1]));
    } else if (s[1] == kImageChannels) {
      size = cv::Size(static_cast<int>(s[3]), static_cast<int>(s[2]));
    } else {
      throw ModelError(path,
                       "input " + inputs[0].ToString() + " is neither [1,3,H,W] nor [1,H,W,3]");
    }
    if (size.width <= 0 || size.height <= 0) size = {options_.input_width, options_.input_height};
  }
  if (size.width <= 0 || size.height <= 0) {
    throw ConfigError("segmentation.input_width",
                      "the model has no static input size: set "
                      "segmentation.input_width/input_height");
  }
  if (size.width % 32 != 0 || size.height % 32 != 0) {
    throw ModelError(path, "input size " + std::to_string(size.width) + "x" +
                               std::to_string(size.height) + " is not a multiple of 32");
  }
  layout_.network_size = size;
  layout_.boxes_normalized =
      options_.box_units == "normalized" || (options_.box_units == "auto" && input_nhwc_);
}

void YoloSegmenter::InspectOutputs(const std::vector<cv::Mat>& outputs) {
  const std::string& path = options_.model_path;
  // YOLOv8-seg and YOLO11-seg share this head; the family name says what the file claims to be.
  const std::string expected = "(" + family_.name +
                               ") expected the YOLOv8/YOLO11-seg head: predictions "
                               "[1,4+classes+32,anchors] and prototypes [1,32,H/4,W/4] or "
                               "[1,H/4,W/4,32]";
  if (outputs.size() != 2) {
    throw ModelError(path, "has " + std::to_string(outputs.size()) + " outputs; " + expected);
  }
  predictions_output_ = outputs[0].dims == 3 ? 0 : 1;
  protos_output_ = 1 - predictions_output_;
  const auto pred = TensorShape(outputs[predictions_output_]);
  const auto proto = TensorShape(outputs[protos_output_]);
  const std::string got = "; got " + ShapeToString(pred) + " and " + ShapeToString(proto);
  if (pred.size() != 3 || proto.size() != 4 || pred[0] != 1 || proto[0] != 1) {
    throw ModelError(path, expected + got);
  }
  const int64_t nm = pred[1] - kBoxChannels - layout_.num_classes;
  const cv::Size proto_size(layout_.network_size.width / kProtoStride,
                            layout_.network_size.height / kProtoStride);
  if (nm > 0 && proto[3] == nm && proto[1] == proto_size.height && proto[2] == proto_size.width) {
    layout_.protos_nhwc = true;
  } else if (nm > 0 && proto[1] == nm && proto[2] == proto_size.height &&
             proto[3] == proto_size.width) {
    layout_.protos_nhwc = false;
  } else {
    throw ModelError(path, expected + " for " + std::to_string(layout_.num_classes) +
                               " classes at input " + std::to_string(layout_.network_size.width) +
                               "x" + std::to_string(layout_.network_size.height) + got);
  }
  layout_.num_mask_coeffs = static_cast<int>(nm);
  layout_.proto_size = proto_size;
  layout_.num_anchors = static_cast<int>(pred[2]);
  const int anchors = ExpectedYoloAnchors(layout_.network_size);
  if (layout_.num_anchors != anchors) {
    throw ModelError(path, "has " + std::to_string(layout_.num_anchors) + " anchors, but a " +
                               std::to_string(layout_.network_size.width) + "x" +
                               std::to_string(layout_.network_size.height) + " input gives " +
                               std::to_string(anchors) + " (strides 8/16/32)");
  }
}

std::vector<cv::Mat> YoloSegmenter::RunNetwork(const cv::Mat& bgr, const Letterbox& box) {
  const cv::Mat canvas =
      ApplyLetterbox(bgr, box, layout_.network_size, cv::Scalar::all(options_.pad_value));
  const TensorLayout layout = input_nhwc_ ? TensorLayout::kNhwc : TensorLayout::kNchw;
  return backend_->Run({ImageToTensor(canvas, ImageNormalization{}, layout)});
}

std::vector<Instance> YoloSegmenter::Segment(const io::InputFrame& frame) {
  const std::string where = frame.image_path.empty() ? "segmentation" : frame.image_path;
  if (frame.image.empty()) throw InputError(where, "empty image given to segmentation");
  if (frame.image.type() != CV_8UC3) {
    throw InputError(where, "segmentation needs an 8-bit 3-channel BGR image, got type " +
                                std::to_string(frame.image.type()));
  }
  const Letterbox box = ComputeLetterbox(frame.image.size(), layout_.network_size);
  const std::vector<cv::Mat> outputs = RunNetwork(frame.image, box);
  return DecodeYoloSegmentation(outputs[predictions_output_], outputs[protos_output_], layout_, box,
                                frame.image.size(), decode_);
}

}  // namespace dropd::perception
