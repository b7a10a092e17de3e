#pragma once

// Runs TorchScript exports (torch.jit.trace / torch.jit.script, saved with .save()) through
// libtorch. This is the path for ViT-based depth networks (Depth Anything V2, UniDepthV2) whose
// attention graphs OpenCV 4.6 DNN cannot import. TorchScript stores no static shapes, so Outputs()
// reflects the latest Run(); wrappers run a dummy input at load time to check them. The forward
// result may be a tensor, a tuple/list of tensors or a dict of tensors (ordered by key).
// Compiled only when DROPD_HAVE_TORCH is defined; the libtorch headers stay inside the .cc file.

#include <memory>
#include <string>
#include <vector>

#include "dropd/perception/inference_backend.h"

namespace dropd::perception {

class TorchScriptBackend : public InferenceBackend {
 public:
  explicit TorchScriptBackend(const BackendOptions& options);
  ~TorchScriptBackend() override;

  void Load(const std::string& model_path) override;
  std::vector<TensorInfo> Inputs() const override;
  std::vector<TensorInfo> Outputs() const override;
  std::vector<cv::Mat> Run(const std::vector<cv::Mat>& inputs) override;
  std::string Name() const override { return "torch"; }
  std::string ModelPath() const override { return model_path_; }

  // True when libtorch was built with CUDA and sees a device.
  static bool CudaAvailable();

 private:
  struct Impl;
  BackendOptions options_;
  std::string model_path_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dropd::perception
