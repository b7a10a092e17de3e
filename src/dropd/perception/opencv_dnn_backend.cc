#include "dropd/perception/opencv_dnn_backend.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iterator>

#include "dropd/core/errors.h"
#include "dropd/perception/onnx_graph_simplifier.h"
#include "dropd/perception/proto_wire_reader.h"
#include "dropd/perception/tensor_utils.h"

namespace dropd::perception {

OpencvDnnBackend::OpencvDnnBackend(const BackendOptions& options) : options_(options) {
  options_.Check();
  if (options_.num_threads > 0) cv::setNumThreads(options_.num_threads);
}

bool OpencvDnnBackend::CudaAvailable() {
  const auto targets = cv::dnn::getAvailableTargets(cv::dnn::DNN_BACKEND_CUDA);
  return std::find(targets.begin(), targets.end(), cv::dnn::DNN_TARGET_CUDA) != targets.end();
}

void OpencvDnnBackend::Load(const std::string& model_path) {
  model_path_ = model_path;
  if (options_.simplify_graph) {
    std::ifstream file(model_path, std::ios::binary);
    std::string model((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    if (!file.bad() && !model.empty()) {
      LoadFromMemory(model_path, model);
      return;
    }
  }
  const OnnxModelInfo info = ReadOnnxModelInfo(model_path);  // throws ModelError
  if (info.inputs.empty()) throw ModelError(model_path, "the ONNX graph declares no inputs");
  try {
    net_ = cv::dnn::readNetFromONNX(model_path);
  } catch (const cv::Exception& e) {
    throw ModelError(model_path, std::string("OpenCV DNN cannot load it: ") + e.what());
  }
  Finish(info);
}

// The simplified graph; empty when nothing matched or the rewrite failed (a model DropD cannot
// simplify still loads as it is).
std::string OpencvDnnBackend::Simplified(const std::string& model) const {
  const auto start = std::chrono::steady_clock::now();
  try {
    OnnxGraphSimplification s = OnnxGraphSimplifier({}).Simplify(model);
    if (!s.changed()) return {};
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    spdlog::info("opencv-dnn: simplified {} in {:.0f} ms: {}", model_path_, ms, s.Summary());
    return std::move(s.model);
  } catch (const ProtoWireError& e) {
    spdlog::warn("opencv-dnn: cannot simplify {} ({}); loading it as it is", model_path_, e.what());
    return {};
  }
}

void OpencvDnnBackend::LoadFromMemory(const std::string& model_path, const std::string& model) {
  model_path_ = model_path;
  const OnnxModelInfo info = ReadOnnxModelInfoFromBytes(model, model_path);
  if (info.inputs.empty()) throw ModelError(model_path, "the ONNX graph declares no inputs");
  const std::string simplified = options_.simplify_graph ? Simplified(model) : std::string();
  const std::string& bytes = simplified.empty() ? model : simplified;
  try {
    net_ = cv::dnn::readNetFromONNX(bytes.data(), bytes.size());
  } catch (const cv::Exception& e) {
    if (&bytes == &model) {
      throw ModelError(model_path, std::string("OpenCV DNN cannot load it: ") + e.what());
    }
    spdlog::warn("opencv-dnn: OpenCV cannot load the simplified {}; loading it as it is",
                 model_path);
    try {
      net_ = cv::dnn::readNetFromONNX(model.data(), model.size());
    } catch (const cv::Exception& e2) {
      throw ModelError(model_path, std::string("OpenCV DNN cannot load it: ") + e2.what());
    }
  }
  Finish(info);
}

void OpencvDnnBackend::Finish(const OnnxModelInfo& info) {
  if (net_.empty()) throw ModelError(model_path_, "OpenCV DNN returned an empty network");
  inputs_ = info.inputs;
  outputs_ = info.outputs;
  std::vector<std::string> input_names;
  for (const auto& input : inputs_) input_names.push_back(input.name);
  net_.setInputsNames(input_names);
  SelectDevice();
  ResolveOutputLayerNames();
  std::string signature;
  for (const auto& t : inputs_) signature += " in " + t.ToString();
  for (const auto& t : outputs_) signature += " out " + t.ToString();
  spdlog::debug("opencv-dnn loaded {}:{}", model_path_, signature);
}

void OpencvDnnBackend::SelectDevice() {
  if (options_.device == "cuda") {
    if (!CudaAvailable()) {
      throw ConfigError("backend.device",
                        "'cuda' requested but this OpenCV has no CUDA DNN backend or no CUDA "
                        "device (Debian's OpenCV is CPU-only); use 'cpu' or an OpenCV built with "
                        "-DWITH_CUDA=ON -DOPENCV_DNN_CUDA=ON");
    }
    net_.setPreferableBackend(cv::dnn::DNN_BACKEND_CUDA);
    net_.setPreferableTarget(cv::dnn::DNN_TARGET_CUDA);
    return;
  }
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
}

// OpenCV names a layer after the first output of its ONNX node, so graph output names normally
// are layer names. Some importers fuse the final node (Identity) away; then the unconnected output
// layers, which OpenCV lists in graph order, stand in for the declared outputs.
void OpencvDnnBackend::ResolveOutputLayerNames() {
  const std::vector<std::string> layer_names = net_.getLayerNames();
  const std::vector<std::string> unconnected = net_.getUnconnectedOutLayersNames();
  forward_names_.clear();
  bool all_found = true;
  for (const auto& output : outputs_) {
    const bool found =
        std::find(layer_names.begin(), layer_names.end(), output.name) != layer_names.end();
    all_found = all_found && found;
    forward_names_.push_back(output.name);
  }
  if (all_found) return;
  if (unconnected.size() != outputs_.size()) {
    throw ModelError(model_path_, "OpenCV DNN exposes " + std::to_string(unconnected.size()) +
                                      " output layers but the ONNX graph declares " +
                                      std::to_string(outputs_.size()));
  }
  forward_names_ = unconnected;
}

std::vector<cv::Mat> OpencvDnnBackend::Run(const std::vector<cv::Mat>& inputs) {
  if (inputs.size() != inputs_.size()) {
    throw InputError(model_path_, "expected " + std::to_string(inputs_.size()) +
                                      " input tensors, got " + std::to_string(inputs.size()));
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const auto shape = TensorShape(inputs[i]);
    const auto& declared = inputs_[i].shape;
    bool matches = inputs[i].type() == CV_32F && shape.size() == declared.size();
    for (std::size_t d = 0; matches && d < shape.size(); ++d) {
      matches = declared[d] <= 0 || declared[d] == shape[d];
    }
    if (!matches) {
      throw InputError(model_path_, "input '" + inputs_[i].name + "' expects a float tensor " +
                                        ShapeToString(declared) + ", got " + ShapeToString(shape));
    }
    net_.setInput(inputs[i], inputs_[i].name);
  }
  std::vector<cv::Mat> outputs;
  try {
    net_.forward(outputs, forward_names_);
  } catch (const cv::Exception& e) {
    throw ModelError(model_path_, std::string("inference failed: ") + e.what());
  }
  for (auto& out : outputs) out = out.clone();  // forward() reuses its buffers on the next call
  return outputs;
}

}  // namespace dropd::perception
