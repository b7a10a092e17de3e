#pragma once

// Runs ONNX models with OpenCV's DNN module (cv::dnn::readNetFromONNX). The CNNs DropD uses
// (FastDepth, YOLOv8-seg, MediaPipe selfie, XFeat) all run here on the CPU; with device "cuda" the
// CUDA backend/target is selected when the installed OpenCV was built with it. Names and declared
// shapes come from the ONNX file itself (see onnx_model_info.h).

#include <opencv2/dnn.hpp>

#include <string>
#include <vector>

#include "dropd/perception/inference_backend.h"
#include "dropd/perception/onnx_model_info.h"

namespace dropd::perception {

class OpencvDnnBackend : public InferenceBackend {
 public:
  explicit OpencvDnnBackend(const BackendOptions& options);

  void Load(const std::string& model_path) override;
  // Loads a serialized ONNX model from memory (e.g. a copy rewritten for another input size);
  // `model_path` names it in logs and errors and is what ModelPath() returns. Both loads simplify
  // the graph first unless BackendOptions::simplify_graph is off (onnx_graph_simplifier.h).
  void LoadFromMemory(const std::string& model_path, const std::string& model);
  std::vector<TensorInfo> Inputs() const override { return inputs_; }
  std::vector<TensorInfo> Outputs() const override { return outputs_; }
  std::vector<cv::Mat> Run(const std::vector<cv::Mat>& inputs) override;
  std::string Name() const override { return "opencv"; }
  std::string ModelPath() const override { return model_path_; }

  // True when this OpenCV has a usable CUDA DNN target (compiled in and a device present).
  static bool CudaAvailable();

 private:
  std::string Simplified(const std::string& model) const;
  void Finish(const OnnxModelInfo& info);
  void SelectDevice();
  void ResolveOutputLayerNames();

  BackendOptions options_;
  std::string model_path_;
  cv::dnn::Net net_;
  std::vector<TensorInfo> inputs_;
  std::vector<TensorInfo> outputs_;
  // Names to pass to Net::forward, in the order of outputs_.
  std::vector<std::string> forward_names_;
};

}  // namespace dropd::perception
