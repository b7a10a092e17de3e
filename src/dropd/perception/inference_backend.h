#pragma once

// The one seam between DropD's model wrappers and the libraries that execute networks. A backend
// loads a model file, reports the names and shapes of its inputs and outputs, and runs float
// tensors stored as N-dimensional CV_32F cv::Mat (the layout OpenCV DNN uses natively). Wrappers
// (depth, segmentation, keypoints) stay independent of the runtime, so the same wrapper runs an
// ONNX file through OpenCV DNN or a TorchScript export through libtorch.

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace dropd::perception {

// Name and shape of one model input or output. A dimension of -1 is unknown until the model runs
// (dynamic axes in ONNX, every axis in TorchScript).
struct TensorInfo {
  std::string name;
  std::vector<int64_t> shape;

  bool HasStaticShape() const;
  std::string ToString() const;  // e.g. "input_0[1,3,224,224]"
};

struct BackendOptions {
  // "opencv" (OpenCV DNN, ONNX files) or "torch" (libtorch, TorchScript .pt files).
  std::string kind = "opencv";
  // "cpu" or "cuda". "cuda" needs an OpenCV built with CUDA DNN, or a CUDA build of libtorch;
  // otherwise loading fails with a ConfigError that says so.
  std::string device = "cpu";
  // Worker threads of the library; 0 leaves its default. Both OpenCV's and libtorch's thread pools
  // are process-wide, so the last backend created decides: with the three modules running
  // concurrently on few cores, 1 thread per module avoids oversubscription.
  int num_threads = 0;
  // OpenCV DNN only: remove layout noise of TFLite-converted ONNX graphs (cancelling Transposes,
  // separate Pads, ReLU6 spelled with two Relus and two Subs) in memory before loading; exact up
  // to float rounding, ~35% less FastDepth time (onnx_graph_simplifier.h). Off: the file as is.
  bool simplify_graph = true;

  // Throws ConfigError naming "<prefix>.kind" etc.
  void Check(const std::string& prefix = "backend") const;
};

class InferenceBackend {
 public:
  virtual ~InferenceBackend() = default;

  // Loads the model. Throws ModelError for a missing, truncated or unreadable file, and ConfigError
  // for a device the library was not built for.
  virtual void Load(const std::string& model_path) = 0;

  // Inputs / outputs in the order Run() takes and returns them. For formats without static shapes
  // (TorchScript) Outputs() describes the most recent Run() and is empty before the first one.
  virtual std::vector<TensorInfo> Inputs() const = 0;
  virtual std::vector<TensorInfo> Outputs() const = 0;

  // One CV_32F N-d Mat per input, in Inputs() order. Returns the outputs as CV_32F N-d Mats that
  // the caller owns (no buffer is reused across calls). Throws InputError for tensors that do not
  // match a static input shape, ModelError if the runtime fails.
  virtual std::vector<cv::Mat> Run(const std::vector<cv::Mat>& inputs) = 0;

  virtual std::string Name() const = 0;  // "opencv" or "torch"
  virtual std::string ModelPath() const = 0;
};

// Creates the backend for options.kind (unloaded). Throws ConfigError for an unknown kind or for
// "torch" when DropD was built without libtorch.
std::unique_ptr<InferenceBackend> MakeInferenceBackend(const BackendOptions& options);

// Guesses the backend kind from a model file name: ".onnx" -> "opencv", ".pt"/".pth"/".ts" ->
// "torch"; empty string when the extension says nothing.
std::string BackendKindForModel(const std::string& model_path);

}  // namespace dropd::perception
