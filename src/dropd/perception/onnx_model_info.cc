#include "dropd/perception/onnx_model_info.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>
#include <string_view>

#include "dropd/core/errors.h"
#include "dropd/perception/onnx_proto_fields.h"
#include "dropd/perception/proto_wire_reader.h"

namespace dropd::perception {
namespace {

std::vector<int64_t> ParseShape(std::string_view shape_bytes) {
  std::vector<int64_t> shape;
  ProtoWireReader shape_reader(shape_bytes);
  while (shape_reader.Next()) {
    if (shape_reader.field() != kShapeDim) {
      shape_reader.Skip();
      continue;
    }
    int64_t value = -1;  // dim_param or unset: dynamic
    ProtoWireReader dim(shape_reader.Bytes());
    while (dim.Next()) {
      if (dim.field() == kDimValue && dim.wire() == WireType::kVarint) {
        value = static_cast<int64_t>(dim.Varint());
      } else {
        dim.Skip();
      }
    }
    shape.push_back(value > 0 ? value : -1);
  }
  return shape;
}

std::string TensorName(std::string_view tensor_bytes) {
  ProtoWireReader tensor(tensor_bytes);
  while (tensor.Next()) {
    if (tensor.field() == kTensorName) return std::string(tensor.Bytes());
    tensor.Skip();
  }
  return "";
}

void ParseGraph(std::string_view graph_bytes, OnnxModelInfo* info) {
  std::vector<TensorInfo> declared_inputs;
  std::set<std::string> initializers;
  ProtoWireReader graph(graph_bytes);
  while (graph.Next()) {
    switch (graph.field()) {
      case kGraphNode:
        graph.Bytes();
        ++info->num_nodes;
        break;
      case kGraphInitializer:
        initializers.insert(TensorName(graph.Bytes()));
        break;
      case kGraphInput:
        declared_inputs.push_back(ParseOnnxValueInfo(graph.Bytes()));
        break;
      case kGraphOutput:
        info->outputs.push_back(ParseOnnxValueInfo(graph.Bytes()));
        break;
      default:
        graph.Skip();
    }
  }
  for (auto& input : declared_inputs) {
    if (initializers.count(input.name) == 0) info->inputs.push_back(std::move(input));
  }
}

int64_t ParseOpset(std::string_view bytes) {
  std::string domain;
  int64_t version = 0;
  ProtoWireReader opset(bytes);
  while (opset.Next()) {
    if (opset.field() == kOpsetDomain) {
      domain = std::string(opset.Bytes());
    } else if (opset.field() == kOpsetVersion) {
      version = static_cast<int64_t>(opset.Varint());
    } else {
      opset.Skip();
    }
  }
  return domain.empty() || domain == "ai.onnx" ? version : 0;
}

void ParseMetadataEntry(std::string_view bytes, std::map<std::string, std::string>* metadata) {
  std::string key;
  std::string value;
  ProtoWireReader entry(bytes);
  while (entry.Next()) {
    if (entry.field() == kEntryKey && entry.wire() == WireType::kLengthDelimited) {
      key = std::string(entry.Bytes());
    } else if (entry.field() == kEntryValue && entry.wire() == WireType::kLengthDelimited) {
      value = std::string(entry.Bytes());
    } else {
      entry.Skip();
    }
  }
  if (!key.empty()) (*metadata)[key] = value;
}

}  // namespace

TensorInfo ParseOnnxValueInfo(std::string_view bytes) {
  TensorInfo info;
  ProtoWireReader value_info(bytes);
  while (value_info.Next()) {
    if (value_info.field() == kValueInfoName) {
      info.name = std::string(value_info.Bytes());
    } else if (value_info.field() == kValueInfoType) {
      ProtoWireReader type(value_info.Bytes());
      while (type.Next()) {
        if (type.field() != kTypeTensor) {
          type.Skip();
          continue;
        }
        ProtoWireReader tensor(type.Bytes());
        while (tensor.Next()) {
          if (tensor.field() == kTypeTensorShape) {
            info.shape = ParseShape(tensor.Bytes());
          } else {
            tensor.Skip();
          }
        }
      }
    } else {
      value_info.Skip();
    }
  }
  return info;
}

OnnxModelInfo ReadOnnxModelInfo(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw ModelError(path, "file not found (check the model path and DROPD_MODELS)");
  }
  std::ifstream in(path, std::ios::binary);
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw ModelError(path, "cannot read the file");
  return ReadOnnxModelInfoFromBytes(data, path);
}

OnnxModelInfo ReadOnnxModelInfoFromBytes(std::string_view data, const std::string& name) {
  if (data.empty()) throw ModelError(name, "the file is empty");
  OnnxModelInfo info;
  bool has_graph = false;
  try {
    ProtoWireReader model(data);
    while (model.Next()) {
      if (model.field() == kModelIrVersion && model.wire() == WireType::kVarint) {
        info.ir_version = static_cast<int64_t>(model.Varint());
      } else if (model.field() == kModelGraph && model.wire() == WireType::kLengthDelimited) {
        ParseGraph(model.Bytes(), &info);
        has_graph = true;
      } else if (model.field() == kModelOpsetImport && model.wire() == WireType::kLengthDelimited) {
        info.opset = std::max(info.opset, ParseOpset(model.Bytes()));
      } else if (model.field() == kModelMetadataProps &&
                 model.wire() == WireType::kLengthDelimited) {
        ParseMetadataEntry(model.Bytes(), &info.metadata);
      } else {
        model.Skip();
      }
    }
  } catch (const ProtoWireError& e) {
    throw ModelError(name,
                     std::string("not a valid ONNX file (truncated or corrupt: ") + e.what() + ")");
  }
  if (!has_graph || info.ir_version <= 0 || info.num_nodes == 0 || info.outputs.empty()) {
    throw ModelError(name, "not a valid ONNX model (no graph, nodes or outputs found)");
  }
  return info;
}

}  // namespace dropd::perception
