#include "dropd/perception/network_depth_estimator.h"

#include <spdlog/spdlog.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"

namespace dropd::perception {
namespace {

constexpr double kMillimetresToMetres = 1e-3;
// A depth plane keeps the aspect ratio of the network input (decoders upsample by integer
// factors); a larger mismatch means the chosen output is not a depth map (e.g. detections).
constexpr double kMaxAspectMismatch = 0.1;
// Nominal raw image used for the load-time check of models without static shapes (TUM, VGA).
const cv::Size kNominalImageSize(640, 480);

int RoundToMultiple(double value, int multiple, int at_least) {
  int rounded = static_cast<int>(std::lround(value / multiple)) * multiple;
  if (rounded < at_least) rounded = static_cast<int>(std::ceil(value / multiple)) * multiple;
  return std::max(rounded, multiple);
}

}  // namespace

void NetworkDepthEstimator::Options::Check() const {
  if (name.empty()) throw ConfigError("depth.name", "must not be empty");
  if (model_path.empty()) throw ConfigError("depth.model", "a model path is required");
  backend.Check("depth.backend");
  if (resize_mode != "fixed" && resize_mode != "keep_aspect") {
    throw ConfigError("depth.resize_mode",
                      "must be 'fixed' or 'keep_aspect', got '" + resize_mode + "'");
  }
  CheckIntRange("depth.size_multiple", size_multiple, 1, kMaxNetworkInputSide);
  CheckIntRange("depth.input_width", input_width, 0, kMaxNetworkInputSide);
  CheckIntRange("depth.input_height", input_height, 0, kMaxNetworkInputSide);
  if (resize_mode == "fixed") {
    if (input_width < 0 || input_height < 0 || (input_width == 0) != (input_height == 0)) {
      throw ConfigError("depth.input_width",
                        "input_width and input_height must both be positive, "
                        "or both 0 to take them from the model");
    }
    if (input_width % size_multiple != 0 || input_height % size_multiple != 0) {
      throw ConfigError("depth.input_width", "input size " + std::to_string(input_width) + "x" +
                                                 std::to_string(input_height) +
                                                 " is not a multiple of depth.size_multiple (" +
                                                 std::to_string(size_multiple) + ")");
    }
  } else {
    CheckIntRange("depth.short_side", short_side, size_multiple, kMaxNetworkInputSide);
  }
  normalization.Check("depth.normalization");
  ParseTensorLayout(layout, "depth.layout");
  if (output_index < 0) throw ConfigError("depth.output_index", "must be >= 0");
  if (output_units != "metres" && output_units != "millimetres" && output_units != "inverse") {
    throw ConfigError("depth.output_units",
                      "must be 'metres', 'millimetres' or 'inverse', got '" + output_units + "'");
  }
  if (output_units == "inverse" && !(inverse_factor > 0.0)) {
    throw ConfigError("depth.inverse_factor", "must be positive");
  }
  range.Check("depth");
  if (!(min_valid_weight > 0.0 && min_valid_weight <= 1.0)) {
    throw ConfigError("depth.min_valid_weight", "must be in (0, 1]");
  }
}

NetworkDepthEstimator::NetworkDepthEstimator(Options options) : options_(std::move(options)) {
  options_.Check();
  layout_ = ParseTensorLayout(options_.layout, "depth.layout");
  backend_ = MakeInferenceBackend(options_.backend);
  backend_->Load(options_.model_path);
  ValidateModel();
}

NetworkDepthEstimator::~NetworkDepthEstimator() = default;

// Checks the input signature against the options (static shapes), then runs a dummy image so
// dynamic formats reveal their output shapes; any mismatch is a ModelError naming the file.
void NetworkDepthEstimator::ValidateModel() {
  const std::string& path = options_.model_path;
  const auto inputs = backend_->Inputs();
  if (inputs.size() != 1) {
    throw ModelError(path, "a depth network must take exactly one image input, this one takes " +
                               std::to_string(inputs.size()));
  }
  const auto& shape = inputs[0].shape;
  if (!shape.empty()) {  // ONNX: declared shape
    const int c_axis = layout_ == TensorLayout::kNchw ? 1 : 3;
    const int h_axis = layout_ == TensorLayout::kNchw ? 2 : 1;
    if (shape.size() != 4 || (shape[c_axis] > 0 && shape[c_axis] != 3)) {
      throw ModelError(path, "input " + inputs[0].ToString() + " is not a 3-channel " +
                                 ToString(layout_) + " image tensor (depth.layout)");
    }
    const int64_t h = shape[h_axis];
    const int64_t w = shape[h_axis + 1];
    if (h > 0 && w > 0) {
      if (options_.resize_mode != "fixed") {
        throw ModelError(path, "the model has a fixed input size " + std::to_string(w) + "x" +
                                   std::to_string(h) + "; set depth.resize_mode to 'fixed'");
      }
      if (options_.input_width == 0) {
        options_.input_width = static_cast<int>(w);
        options_.input_height = static_cast<int>(h);
      } else if (options_.input_width != w || options_.input_height != h) {
        throw ModelError(path, "the model expects " + std::to_string(w) + "x" + std::to_string(h) +
                                   " input, but depth.input_width/height ask for " +
                                   std::to_string(options_.input_width) + "x" +
                                   std::to_string(options_.input_height));
      }
    }
  }
  if (options_.resize_mode == "fixed" && options_.input_width == 0) {
    throw ConfigError("depth.input_width",
                      "the model has no static input size: set "
                      "depth.input_width and depth.input_height");
  }
  const cv::Size net_size = NetworkInputSize(kNominalImageSize);
  const cv::Mat plane = RunNetwork(cv::Mat(net_size, CV_8UC3, cv::Scalar::all(0)));
  const double aspect_in = static_cast<double>(net_size.width) / net_size.height;
  const double aspect_out = static_cast<double>(plane.cols) / plane.rows;
  if (std::abs(aspect_out / aspect_in - 1.0) > kMaxAspectMismatch) {
    throw ModelError(path, "output " + std::to_string(options_.output_index) + " is a " +
                               std::to_string(plane.cols) + "x" + std::to_string(plane.rows) +
                               " plane for a " + std::to_string(net_size.width) + "x" +
                               std::to_string(net_size.height) +
                               " input: not a depth plane (check depth.output_index)");
  }
  spdlog::info("depth '{}': {} via {}, input {}x{} ({}), output {}x{} ({})", options_.name, path,
               backend_->Name(), net_size.width, net_size.height, options_.resize_mode, plane.cols,
               plane.rows, options_.output_units);
}

cv::Size NetworkDepthEstimator::InputSizeFor(const Options& options, cv::Size image_size) {
  if (options.resize_mode == "fixed") return {options.input_width, options.input_height};
  const double scale =
      static_cast<double>(options.short_side) / std::min(image_size.width, image_size.height);
  const int m = options.size_multiple;
  const bool portrait = image_size.height > image_size.width;
  const int short_target = options.short_side;
  const int w = RoundToMultiple(image_size.width * scale, m, portrait ? short_target : m);
  const int h = RoundToMultiple(image_size.height * scale, m, portrait ? m : short_target);
  return {w, h};
}

cv::Mat NetworkDepthEstimator::RunNetwork(const cv::Mat& image) {
  const cv::Mat tensor = ImageToTensor(image, options_.normalization, layout_);
  const std::vector<cv::Mat> outputs = backend_->Run({tensor});
  if (options_.output_index >= static_cast<int>(outputs.size())) {
    throw ModelError(options_.model_path,
                     "depth.output_index is " + std::to_string(options_.output_index) +
                         " but the model has " + std::to_string(outputs.size()) + " outputs");
  }
  const cv::Mat& output = outputs[options_.output_index];
  cv::Mat plane = TensorPlane(output);
  if (plane.empty()) {
    throw ModelError(options_.model_path,
                     "output " + std::to_string(options_.output_index) + " has shape " +
                         ShapeToString(TensorShape(output)) +
                         ", expected one depth plane ([1,1,H,W], [1,H,W] or [H,W])");
  }
  return plane.clone();  // detach from `outputs`, which dies here
}

cv::Mat NetworkDepthEstimator::Estimate(const io::InputFrame& frame) {
  const std::string where = frame.image_path.empty() ? options_.name : frame.image_path;
  if (frame.image.empty()) throw InputError(where, "empty image given to depth estimation");
  if (frame.image.type() != CV_8UC3) {
    throw InputError(where, "depth estimation needs an 8-bit 3-channel BGR image, got type " +
                                std::to_string(frame.image.type()));
  }
  const cv::Size net_size = NetworkInputSize(frame.image.size());
  cv::Mat resized;
  const bool shrinking = net_size.area() < frame.image.size().area();
  cv::resize(frame.image, resized, net_size, 0.0, 0.0,
             shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
  const cv::Mat plane = RunNetwork(resized);
  DepthCleanupCounts counts;
  cv::Mat depth = PostProcess(plane, frame.image.size(), &counts);
  last_counts_ = counts;
  total_counts_ += counts;
  if (counts.non_finite > 0 && !warned_non_finite_) {
    spdlog::warn("depth '{}': {} non-finite output values in frame {} set invalid (reported once)",
                 options_.name, counts.non_finite, frame.index);
    warned_non_finite_ = true;
  }
  return depth;
}

cv::Mat NetworkDepthEstimator::PostProcess(const cv::Mat& output_plane, cv::Size image_size,
                                           DepthCleanupCounts* counts) const {
  if (output_plane.type() != CV_32FC1 || output_plane.empty()) {
    throw InputError(options_.name, "network output must be a non-empty CV_32FC1 plane");
  }
  cv::Mat depth = output_plane.clone();
  if (options_.output_units == "millimetres") {
    depth *= kMillimetresToMetres;
  } else if (options_.output_units == "inverse") {
    const auto factor = static_cast<float>(options_.inverse_factor);
    depth.forEach<float>([factor](float& v, const int*) {
      if (v > 0.0f) v = factor / v;  // non-positive and NaN stay as they are: invalid
    });
  }
  const DepthCleanupCounts local = ApplyDepthRange(options_.range, &depth);
  if (counts != nullptr) *counts = local;
  return ResizeDepthIgnoringInvalid(depth, image_size, options_.min_valid_weight);
}

}  // namespace dropd::perception
