// Fuzz target: the ONNX graph-signature reader (perception::ReadOnnxModelInfo, a small protobuf
// decoder run on every model before OpenCV loads it).

#include "dropd/perception/onnx_model_info.h"
#include "fuzz/support/fuzz_harness.h"
#include "fuzz/support/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const dropd::fuzz::FuzzInputFile input("model.onnx");
  dropd::fuzz::RunParser([&] {
    const dropd::perception::OnnxModelInfo info =
        dropd::perception::ReadOnnxModelInfo(input.Write(dropd::fuzz::AsText(data, size)).string());
    dropd::fuzz::FuzzRequire(info.num_nodes >= 0, "negative node count");
  });
  return 0;
}
