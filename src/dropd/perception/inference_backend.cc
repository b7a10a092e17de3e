#include "dropd/perception/inference_backend.h"

#include <dlfcn.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

#include "dropd/core/errors.h"
#include "dropd/perception/opencv_dnn_backend.h"

namespace dropd::perception {
namespace {

#ifdef DROPD_HAVE_TORCH
constexpr const char* kTorchPluginName = "libdropd_torchscript.so";
using CreateTorchBackendFn = InferenceBackend* (*)(const BackendOptions&);

// Candidate locations of the libtorch plugin, most specific first: DROPD_TORCH_PLUGIN, next to the
// running program (<prefix>/bin/.. /lib, as built and as installed), the build tree.
std::vector<std::filesystem::path> TorchPluginCandidates() {
  std::vector<std::filesystem::path> candidates;
  if (const char* env = std::getenv("DROPD_TORCH_PLUGIN"); env != nullptr && *env != '\0') {
    candidates.emplace_back(env);
  }
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "lib" / kTorchPluginName);
  candidates.emplace_back(DROPD_TORCH_PLUGIN_PATH);
  // The build tree is usually also "next to the program": try each file once.
  std::vector<std::filesystem::path> unique;
  for (const auto& c : candidates) {
    if (std::find(unique.begin(), unique.end(), c.lexically_normal()) == unique.end()) {
      unique.push_back(c.lexically_normal());
    }
  }
  return unique;
}

// dlopen()s the plugin once per process; the handle is never closed because backends created by
// it live until exit.
CreateTorchBackendFn TorchPluginFactory() {
  static std::once_flag once;
  static CreateTorchBackendFn factory = nullptr;
  static std::string failure;
  std::call_once(once, [] {
    for (const auto& path : TorchPluginCandidates()) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec)) continue;
      void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle == nullptr) {
        failure += path.string() + ": " + dlerror() + "; ";
        continue;
      }
      factory =
          reinterpret_cast<CreateTorchBackendFn>(dlsym(handle, "DropdCreateTorchScriptBackend"));
      if (factory != nullptr) {
        spdlog::debug("libtorch plugin loaded from {}", path.string());
        return;
      }
      failure += path.string() + ": no DropdCreateTorchScriptBackend symbol; ";
    }
  });
  if (factory == nullptr) {
    throw ConfigError("backend.kind",
                      "'torch' needs the libtorch plugin " + std::string(kTorchPluginName) +
                          ", which could not be loaded (" +
                          (failure.empty() ? "not found; set DROPD_TORCH_PLUGIN" : failure) + ")");
  }
  return factory;
}
#endif

}  // namespace

std::unique_ptr<InferenceBackend> MakeInferenceBackend(const BackendOptions& options) {
  options.Check();
  if (options.kind == "opencv") return std::make_unique<OpencvDnnBackend>(options);
#ifdef DROPD_HAVE_TORCH
  return std::unique_ptr<InferenceBackend>(TorchPluginFactory()(options));
#else
  throw ConfigError("backend.kind",
                    "'torch' is unavailable: DropD was built without libtorch (install "
                    "libtorch-dev and reconfigure with -DDROPD_WITH_TORCH=ON)");
#endif
}

std::string BackendKindForModel(const std::string& model_path) {
  std::string ext = std::filesystem::path(model_path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".onnx") return "opencv";
  if (ext == ".pt" || ext == ".pth" || ext == ".ts" || ext == ".torchscript") return "torch";
  return "";
}

}  // namespace dropd::perception
