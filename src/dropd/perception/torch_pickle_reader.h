#pragma once

// Reads the tensors of a PyTorch checkpoint written by torch.save in the legacy (non-zip) format,
// without libtorch. Such a file is a sequence of pickles: a magic number, the protocol version,
// system info, the saved object (tensors appear as persistent ids that name a storage), the list of
// storage keys, and then for each key an int64 element count followed by the raw little-endian
// storage data. A small interpreter for the pickle protocol-2 opcodes that torch.save emits
// rebuilds just enough of the object graph to find the state dict. Every read is bounds-checked: a
// truncated or corrupt file raises ModelError, never undefined behaviour.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace dropd::perception {

// One tensor, converted to float whatever its stored type (int64 counters become exact small
// floats). Data is dense in row-major (C) order of `shape`.
struct TorchTensor {
  std::vector<std::int64_t> shape;
  std::vector<float> values;
  std::string dtype;  // storage type the file declared: "float32", "float64", "int64", ...

  std::int64_t numel() const;
};

using TorchStateDict = std::map<std::string, TorchTensor>;

class TorchPickleReader {
 public:
  // Tensors of the dict stored under `entry` in the saved top-level dict (checkpoints such as
  // {'state_dict': ..., 'optimizer': ...}); if the top-level object is itself the dict of tensors,
  // `entry` is not needed. Non-tensor values are ignored. Throws ModelError naming the file.
  static TorchStateDict ReadStateDict(const std::filesystem::path& file,
                                      const std::string& entry = "state_dict");
  // The same on bytes already in memory; `source_name` only labels error messages.
  static TorchStateDict ParseStateDict(std::string_view bytes, const std::string& source_name,
                                       const std::string& entry = "state_dict");
};

}  // namespace dropd::perception
