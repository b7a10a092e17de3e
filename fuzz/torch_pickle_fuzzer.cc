// Fuzz target: legacy torch.save checkpoints (perception::TorchPickleReader, the pickle
// interpreter that loads Key.Net weights). Every tensor it returns must hold exactly as many
// values as its shape says.

#include "dropd/perception/torch_pickle_reader.h"
#include "fuzz/support/fuzz_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  dropd::fuzz::RunParser([&] {
    const dropd::perception::TorchStateDict dict =
        dropd::perception::TorchPickleReader::ParseStateDict(dropd::fuzz::AsText(data, size),
                                                             "fuzz.pth");
    for (const auto& [name, tensor] : dict) {
      dropd::fuzz::FuzzRequire(tensor.numel() >= 0, "negative element count");
      dropd::fuzz::FuzzRequire(static_cast<std::size_t>(tensor.numel()) == tensor.values.size(),
                               "tensor shape and value count differ");
    }
  });
  return 0;
}
