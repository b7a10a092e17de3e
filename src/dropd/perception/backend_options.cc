// Methods of the plain option/shape structs of inference_backend.h. Kept apart from the factory so
// the libtorch plugin (libdropd_torchscript.so) can compile them in without the plugin loader.

#include <algorithm>
#include <string>

#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"
#include "dropd/perception/inference_backend.h"

namespace dropd::perception {

bool TensorInfo::HasStaticShape() const {
  return !shape.empty() && std::all_of(shape.begin(), shape.end(), [](int64_t d) { return d > 0; });
}

std::string TensorInfo::ToString() const {
  std::string text = name + "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) text += ",";
    text += shape[i] > 0 ? std::to_string(shape[i]) : std::string("?");
  }
  return text + "]";
}

void BackendOptions::Check(const std::string& prefix) const {
  if (kind != "opencv" && kind != "torch") {
    throw ConfigError(prefix + ".kind", "must be 'opencv' or 'torch', got '" + kind + "'");
  }
  if (device != "cpu" && device != "cuda") {
    throw ConfigError(prefix + ".device", "must be 'cpu' or 'cuda', got '" + device + "'");
  }
  // 0 = the library's default.
  CheckThreadCount(prefix + ".num_threads", num_threads, 0);
}

}  // namespace dropd::perception
