#include "dropd/perception/onnx_model_info.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>
#include <string_view>

#include "dropd/core/errors.h"

namespace dropd::perception {
namespace {

// Field numbers of onnx.proto (ModelProto, GraphProto, ValueInfoProto, TypeProto, ...).
constexpr int kModelIrVersion = 1;
constexpr int kModelGraph = 7;
constexpr int kModelOpsetImport = 8;
constexpr int kModelMetadataProps = 14;
constexpr int kEntryKey = 1;  // StringStringEntryProto
constexpr int kEntryValue = 2;
constexpr int kOpsetDomain = 1;
constexpr int kOpsetVersion = 2;
constexpr int kGraphNode = 1;
constexpr int kGraphInitializer = 5;
constexpr int kGraphInput = 11;
constexpr int kGraphOutput = 12;
constexpr int kTensorName = 8;
constexpr int kValueInfoName = 1;
constexpr int kValueInfoType = 2;
constexpr int kTypeTensor = 1;
constexpr int kTypeTensorShape = 2;
constexpr int kShapeDim = 1;
constexpr int kDimValue = 1;

enum WireType { kVarint = 0, kFixed64 = 1, kLengthDelimited = 2, kFixed32 = 5 };

// Thrown on malformed protobuf data; converted into ModelError with the file name.
struct ParseFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A cursor over one protobuf message. Unknown fields are skipped, as protobuf requires.
class ProtoReader {
 public:
  explicit ProtoReader(std::string_view data) : data_(data) {}

  bool Next() {
    if (pos_ >= data_.size()) return false;
    const uint64_t key = ReadVarint();
    field_ = static_cast<int>(key >> 3);
    wire_ = static_cast<int>(key & 7);
    if (field_ == 0) throw ParseFailure("field number 0");
    return true;
  }
  int field() const { return field_; }
  int wire() const { return wire_; }

  uint64_t Varint() {
    Expect(kVarint);
    return ReadVarint();
  }
  std::string_view Bytes() {
    Expect(kLengthDelimited);
    const uint64_t size = ReadVarint();
    if (size > data_.size() - pos_) throw ParseFailure("length runs past the end of the data");
    std::string_view out = data_.substr(pos_, size);
    pos_ += size;
    return out;
  }
  void Skip() {
    switch (wire_) {
      case kVarint:
        ReadVarint();
        break;
      case kFixed64:
        Advance(8);
        break;
      case kLengthDelimited:
        Bytes();
        break;
      case kFixed32:
        Advance(4);
        break;
      default:
        throw ParseFailure("unsupported wire type " + std::to_string(wire_));
    }
  }

 private:
  void Expect(int wire) const {
    if (wire_ != wire)
      throw ParseFailure("unexpected wire type for field " + std::to_string(field_));
  }
  void Advance(std::size_t n) {
    if (n > data_.size() - pos_) throw ParseFailure("fixed field runs past the end of the data");
    pos_ += n;
  }
  uint64_t ReadVarint() {
    uint64_t value = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (pos_ >= data_.size()) throw ParseFailure("varint runs past the end of the data");
      const auto byte = static_cast<uint8_t>(data_[pos_++]);
      value |= static_cast<uint64_t>(byte & 0x7f) << shift;
      if ((byte & 0x80) == 0) return value;
    }
    throw ParseFailure("varint longer than 10 bytes");
  }

  std::string_view data_;
  std::size_t pos_ = 0;
  int field_ = 0;
  int wire_ = 0;
};

std::vector<int64_t> ParseShape(std::string_view shape_bytes) {
  std::vector<int64_t> shape;
  ProtoReader shape_reader(shape_bytes);
  while (shape_reader.Next()) {
    if (shape_reader.field() != kShapeDim) {
      shape_reader.Skip();
      continue;
    }
    int64_t value = -1;  // dim_param or unset: dynamic
    ProtoReader dim(shape_reader.Bytes());
    while (dim.Next()) {
      if (dim.field() == kDimValue && dim.wire() == kVarint) {
        value = static_cast<int64_t>(dim.Varint());
      } else {
        dim.Skip();
      }
    }
    shape.push_back(value > 0 ? value : -1);
  }
  return shape;
}

TensorInfo ParseValueInfo(std::string_view bytes) {
  TensorInfo info;
  ProtoReader value_info(bytes);
  while (value_info.Next()) {
    if (value_info.field() == kValueInfoName) {
      info.name = std::string(value_info.Bytes());
    } else if (value_info.field() == kValueInfoType) {
      ProtoReader type(value_info.Bytes());
      while (type.Next()) {
        if (type.field() != kTypeTensor) {
          type.Skip();
          continue;
        }
        ProtoReader tensor(type.Bytes());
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

std::string TensorName(std::string_view tensor_bytes) {
  ProtoReader tensor(tensor_bytes);
  while (tensor.Next()) {
    if (tensor.field() == kTensorName) return std::string(tensor.Bytes());
    tensor.Skip();
  }
  return "";
}

void ParseGraph(std::string_view graph_bytes, OnnxModelInfo* info) {
  std::vector<TensorInfo> declared_inputs;
  std::set<std::string> initializers;
  ProtoReader graph(graph_bytes);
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
        declared_inputs.push_back(ParseValueInfo(graph.Bytes()));
        break;
      case kGraphOutput:
        info->outputs.push_back(ParseValueInfo(graph.Bytes()));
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
  ProtoReader opset(bytes);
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
  ProtoReader entry(bytes);
  while (entry.Next()) {
    if (entry.field() == kEntryKey && entry.wire() == kLengthDelimited) {
      key = std::string(entry.Bytes());
    } else if (entry.field() == kEntryValue && entry.wire() == kLengthDelimited) {
      value = std::string(entry.Bytes());
    } else {
      entry.Skip();
    }
  }
  if (!key.empty()) (*metadata)[key] = value;
}

}  // namespace

OnnxModelInfo ReadOnnxModelInfo(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw ModelError(path, "file not found (check the model path and DROPD_MODELS)");
  }
  std::ifstream in(path, std::ios::binary);
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw ModelError(path, "cannot read the file");
  if (data.empty()) throw ModelError(path, "the file is empty");

  OnnxModelInfo info;
  bool has_graph = false;
  try {
    ProtoReader model(data);
    while (model.Next()) {
      if (model.field() == kModelIrVersion && model.wire() == kVarint) {
        info.ir_version = static_cast<int64_t>(model.Varint());
      } else if (model.field() == kModelGraph && model.wire() == kLengthDelimited) {
        ParseGraph(model.Bytes(), &info);
        has_graph = true;
      } else if (model.field() == kModelOpsetImport && model.wire() == kLengthDelimited) {
        info.opset = std::max(info.opset, ParseOpset(model.Bytes()));
      } else if (model.field() == kModelMetadataProps && model.wire() == kLengthDelimited) {
        ParseMetadataEntry(model.Bytes(), &info.metadata);
      } else {
        model.Skip();
      }
    }
  } catch (const ParseFailure& e) {
    throw ModelError(path,
                     std::string("not a valid ONNX file (truncated or corrupt: ") + e.what() + ")");
  }
  if (!has_graph || info.ir_version <= 0 || info.num_nodes == 0 || info.outputs.empty()) {
    throw ModelError(path, "not a valid ONNX model (no graph, nodes or outputs found)");
  }
  return info;
}

}  // namespace dropd::perception
