#pragma once

// Reads the graph signature (input and output names, element types and shapes) of an ONNX file.
// OpenCV 4.6 DNN exposes neither the input names nor the declared shapes of an ONNX model, and it
// reports a truncated file as an opaque parser error; decoding the few protobuf fields we need
// ourselves gives precise ModelError messages and lets wrappers check shapes before the first run.

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "dropd/perception/inference_backend.h"

namespace dropd::perception {

struct OnnxModelInfo {
  int64_t ir_version = 0;
  int64_t opset = 0;  // default-domain opset, 0 if absent
  int num_nodes = 0;
  // Graph inputs that are not initializers (old exporters list weights as inputs too).
  std::vector<TensorInfo> inputs;
  std::vector<TensorInfo> outputs;
  // ModelProto.metadata_props: exporters record what the model is here (Ultralytics: "description",
  // "task", "imgsz", "names", ...).
  std::map<std::string, std::string> metadata;
};

// Throws ModelError if the file is missing, unreadable, truncated or not an ONNX model.
OnnxModelInfo ReadOnnxModelInfo(const std::string& path);
// The same for a model already in memory (e.g. a rewritten copy); `name` goes into the errors.
OnnxModelInfo ReadOnnxModelInfoFromBytes(std::string_view data, const std::string& name);

// Name and declared shape of one serialized ValueInfoProto (dim_param or unset dims are -1).
// Throws ProtoWireError if it is corrupt.
TensorInfo ParseOnnxValueInfo(std::string_view bytes);

}  // namespace dropd::perception
