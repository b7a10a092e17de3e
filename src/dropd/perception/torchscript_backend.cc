#include "dropd/perception/torchscript_backend.h"

#include <ATen/Parallel.h>
#include <spdlog/spdlog.h>
#include <torch/cuda.h>
#include <torch/script.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "dropd/core/errors.h"
#include "dropd/perception/tensor_utils.h"

namespace dropd::perception {

struct TorchScriptBackend::Impl {
  torch::jit::script::Module module;
  torch::Device device = torch::kCPU;
  std::vector<TensorInfo> inputs;
  std::vector<TensorInfo> outputs;
};

namespace {

cv::Mat TensorToMat(const torch::Tensor& tensor) {
  const torch::Tensor cpu = tensor.detach().to(torch::kCPU, torch::kFloat32).contiguous();
  std::vector<int> sizes(cpu.sizes().begin(), cpu.sizes().end());
  if (sizes.empty()) sizes.push_back(1);                  // a scalar becomes a 1-element tensor
  if (sizes.size() == 1) sizes.insert(sizes.begin(), 1);  // cv::Mat needs >= 2 dims
  cv::Mat mat(static_cast<int>(sizes.size()), sizes.data(), CV_32F);
  std::memcpy(mat.data, cpu.data_ptr<float>(),
              sizeof(float) * static_cast<std::size_t>(cpu.numel()));
  return mat;
}

// Flattens the forward() result into named tensors.
void CollectOutputs(const c10::IValue& value, const std::string& name,
                    std::vector<std::pair<std::string, torch::Tensor>>* out) {
  if (value.isTensor()) {
    out->emplace_back(name, value.toTensor());
  } else if (value.isTuple()) {
    const auto& elements = value.toTupleRef().elements();
    for (std::size_t i = 0; i < elements.size(); ++i) {
      CollectOutputs(elements[i], name + "." + std::to_string(i), out);
    }
  } else if (value.isList()) {
    const auto list = value.toList();
    for (std::size_t i = 0; i < list.size(); ++i) {
      CollectOutputs(list.get(i), name + "." + std::to_string(i), out);
    }
  } else if (value.isGenericDict()) {
    std::vector<std::pair<std::string, c10::IValue>> entries;
    for (const auto& entry : value.toGenericDict()) {
      const auto& key = entry.key();
      entries.emplace_back(key.isString() ? key.toStringRef() : std::to_string(entries.size()),
                           entry.value());
    }
    std::sort(entries.begin(), entries.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [key, v] : entries) CollectOutputs(v, key, out);
  }
  // Other values (None, ints, strings) carry no tensor data and are ignored.
}

}  // namespace

TorchScriptBackend::TorchScriptBackend(const BackendOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  options_.Check();
  if (options_.num_threads > 0) {
    at::set_num_threads(options_.num_threads);
  }
}

TorchScriptBackend::~TorchScriptBackend() = default;

bool TorchScriptBackend::CudaAvailable() { return torch::cuda::is_available(); }

void TorchScriptBackend::Load(const std::string& model_path) {
  model_path_ = model_path;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(model_path, ec)) {
    throw ModelError(model_path, "file not found (check the model path and DROPD_MODELS)");
  }
  if (options_.device == "cuda") {
    if (!CudaAvailable()) {
      throw ConfigError("backend.device",
                        "'cuda' requested but this libtorch has no CUDA support or sees no CUDA "
                        "device (Debian's libtorch is CPU-only); use 'cpu' or a CUDA libtorch");
    }
    impl_->device = torch::Device(torch::kCUDA);
  }
  try {
    impl_->module = torch::jit::load(model_path, impl_->device);
  } catch (const c10::Error& e) {
    throw ModelError(model_path, std::string("libtorch cannot load it as TorchScript (truncated, "
                                             "or not saved with torch.jit.save?): ") +
                                     e.what_without_backtrace());
  }
  impl_->module.eval();
  impl_->inputs.clear();
  const auto& schema = impl_->module.get_method("forward").function().getSchema();
  for (std::size_t i = 1; i < schema.arguments().size(); ++i) {  // argument 0 is self
    impl_->inputs.push_back({schema.arguments()[i].name(), {}});
  }
  if (impl_->inputs.empty()) throw ModelError(model_path, "forward() takes no tensor argument");
  spdlog::debug("torchscript loaded {} ({} inputs)", model_path, impl_->inputs.size());
}

std::vector<TensorInfo> TorchScriptBackend::Inputs() const { return impl_->inputs; }
std::vector<TensorInfo> TorchScriptBackend::Outputs() const { return impl_->outputs; }

std::vector<cv::Mat> TorchScriptBackend::Run(const std::vector<cv::Mat>& inputs) {
  if (inputs.size() != impl_->inputs.size()) {
    throw InputError(model_path_, "expected " + std::to_string(impl_->inputs.size()) +
                                      " input tensors, got " + std::to_string(inputs.size()));
  }
  std::vector<c10::IValue> args;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const cv::Mat& mat = inputs[i];
    if (mat.type() != CV_32F || !mat.isContinuous()) {
      throw InputError(model_path_, "input tensors must be continuous CV_32F Mats");
    }
    const std::vector<int64_t> shape = TensorShape(mat);
    impl_->inputs[i].shape = shape;
    // from_blob does not copy; the Mat outlives forward(), and .to() copies for CUDA.
    auto tensor = torch::from_blob(const_cast<uchar*>(mat.data), shape, torch::kFloat32);
    args.emplace_back(tensor.to(impl_->device));
  }
  std::vector<std::pair<std::string, torch::Tensor>> named;
  try {
    c10::InferenceMode guard;
    CollectOutputs(impl_->module.forward(args), "output", &named);
  } catch (const c10::Error& e) {
    throw ModelError(model_path_, std::string("inference failed: ") + e.what_without_backtrace());
  } catch (const std::exception& e) {  // TorchScript interpreter errors (shape mismatches ...)
    throw ModelError(model_path_, std::string("inference failed: ") + e.what());
  }
  if (named.empty()) throw ModelError(model_path_, "forward() returned no tensor");
  std::vector<cv::Mat> outputs;
  impl_->outputs.clear();
  for (const auto& [name, tensor] : named) {
    outputs.push_back(TensorToMat(tensor));
    impl_->outputs.push_back({name, TensorShape(outputs.back())});
  }
  return outputs;
}

}  // namespace dropd::perception
