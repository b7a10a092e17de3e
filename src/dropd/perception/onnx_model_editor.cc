#include "dropd/perception/onnx_model_editor.h"

#include <functional>
#include <set>
#include <stdexcept>
#include <utility>

#include "dropd/perception/onnx_model_info.h"
#include "dropd/perception/onnx_proto_fields.h"
#include "dropd/perception/proto_wire_reader.h"
#include "dropd/perception/proto_wire_writer.h"

namespace dropd::perception {
namespace {

// Room for edits that grow a message (longer varints, larger constants) without regrowing.
constexpr std::size_t kSlackBytes = 4096;

using Edit = std::function<std::string(std::string_view)>;

// Copies `message`, passing each length-delimited `field` through `edit`.
std::string RewriteField(std::string_view message, int field, const Edit& edit) {
  ProtoWireWriter out;
  out.Reserve(message.size() + kSlackBytes);
  ProtoWireReader reader(message);
  while (reader.Next()) {
    if (reader.field() == field && reader.wire() == WireType::kLengthDelimited) {
      out.Bytes(field, edit(reader.Bytes()));
    } else {
      reader.Skip();
      out.Raw(reader.FieldBytes());
    }
  }
  return out.Release();
}

// A TensorShapeProto.Dimension with dim_value `value` where its value or parameter was.
std::string RewriteDim(std::string_view dim, int64_t value) {
  ProtoWireWriter out;
  bool written = false;
  ProtoWireReader reader(dim);
  while (reader.Next()) {
    reader.Skip();
    if (reader.field() == kDimValue || reader.field() == kDimParam) {
      if (!written) out.Varint(kDimValue, static_cast<uint64_t>(value));
      written = true;
    } else {
      if (!written) out.Varint(kDimValue, static_cast<uint64_t>(value));
      written = true;
      out.Raw(reader.FieldBytes());
    }
  }
  if (!written) out.Varint(kDimValue, static_cast<uint64_t>(value));
  return out.Release();
}

std::string RewriteShape(std::string_view shape, const std::vector<int64_t>& dims) {
  std::size_t index = 0;
  std::string out = RewriteField(shape, kShapeDim, [&](std::string_view dim) {
    if (index >= dims.size()) throw ProtoWireError("shape has more dims than the new shape");
    const int64_t value = dims[index++];
    return value < 0 ? std::string(dim) : RewriteDim(dim, value);
  });
  if (index != dims.size()) {
    throw ProtoWireError("shape has " + std::to_string(index) + " dims, the new shape " +
                         std::to_string(dims.size()));
  }
  return out;
}

std::string RewriteValueInfo(std::string_view value_info, const std::vector<int64_t>& dims) {
  return RewriteField(value_info, kValueInfoType, [&](std::string_view type) {
    return RewriteField(type, kTypeTensor, [&](std::string_view tensor_type) {
      return RewriteField(tensor_type, kTypeTensorShape,
                          [&](std::string_view shape) { return RewriteShape(shape, dims); });
    });
  });
}

std::string ValueInfoName(std::string_view value_info) {
  ProtoWireReader reader(value_info);
  while (reader.Next()) {
    if (reader.field() == kValueInfoName && reader.wire() == WireType::kLengthDelimited) {
      return std::string(reader.Bytes());
    }
    reader.Skip();
  }
  return "";
}

// The tensor of a Constant node's "value" attribute, empty if the node has none.
std::string_view ConstantValue(std::string_view attribute) {
  std::string name;
  std::string_view tensor;
  ProtoWireReader reader(attribute);
  while (reader.Next()) {
    if (reader.field() == kAttributeName && reader.wire() == WireType::kLengthDelimited) {
      name = std::string(reader.Bytes());
    } else if (reader.field() == kAttributeTensor && reader.wire() == WireType::kLengthDelimited) {
      tensor = reader.Bytes();
    } else {
      reader.Skip();
    }
  }
  return name == "value" ? tensor : std::string_view{};
}

}  // namespace

OnnxModelEditor::OnnxModelEditor(std::string model) : model_(std::move(model)) {
  bool has_graph = false;
  ProtoWireReader reader(model_);
  while (reader.Next()) {
    if (reader.field() == kModelGraph && reader.wire() == WireType::kLengthDelimited) {
      graph_ = reader.Bytes();
      has_graph = true;
    } else {
      reader.Skip();
    }
  }
  if (!has_graph) throw ProtoWireError("the model has no graph");
  ParseGraph(graph_);
}

void OnnxModelEditor::ParseGraph(std::string_view graph) {
  std::vector<TensorInfo> declared;
  std::set<std::string> initializers;
  ProtoWireReader reader(graph);
  while (reader.Next()) {
    const bool message = reader.wire() == WireType::kLengthDelimited;
    if (reader.field() == kGraphNode && message) {
      ParseNode(reader.Bytes());
    } else if (reader.field() == kGraphInitializer && message) {
      OnnxTensor tensor = OnnxTensor::Parse(reader.Bytes());
      initializers.insert(tensor.name());
      constants_.push_back({tensor.name(), std::move(tensor), -1});
    } else if (reader.field() == kGraphInput && message) {
      declared.push_back(ParseOnnxValueInfo(reader.Bytes()));
    } else if (reader.field() == kGraphOutput && message) {
      outputs_.push_back(ParseOnnxValueInfo(reader.Bytes()));
    } else {
      reader.Skip();
    }
  }
  for (auto& input : declared) {
    if (initializers.count(input.name) == 0) inputs_.push_back(std::move(input));
  }
}

void OnnxModelEditor::ParseNode(std::string_view bytes) {
  OnnxNode node;
  node.bytes = bytes;
  std::string_view value;
  ProtoWireReader reader(bytes);
  while (reader.Next()) {
    const bool message = reader.wire() == WireType::kLengthDelimited;
    if (reader.field() == kNodeInput && message) {
      node.inputs.emplace_back(reader.Bytes());
    } else if (reader.field() == kNodeOutput && message) {
      node.outputs.emplace_back(reader.Bytes());
    } else if (reader.field() == kNodeOpType && message) {
      node.op_type = std::string(reader.Bytes());
    } else if (reader.field() == kNodeAttribute && message) {
      const std::string_view tensor = ConstantValue(reader.Bytes());
      if (!tensor.empty()) value = tensor;
    } else {
      reader.Skip();
    }
  }
  if (node.op_type == "Constant" && !value.empty() && node.outputs.size() == 1) {
    constants_.push_back(
        {node.outputs[0], OnnxTensor::Parse(value), static_cast<int>(nodes_.size())});
  }
  nodes_.push_back(std::move(node));
}

void OnnxModelEditor::ReplaceConstant(const std::string& name, std::string tensor_bytes) {
  for (const auto& constant : constants_) {
    if (constant.name == name) {
      replaced_[name] = std::move(tensor_bytes);
      return;
    }
  }
  throw std::out_of_range("the graph has no constant '" + name + "'");
}

void OnnxModelEditor::SetShape(const std::string& name, const std::vector<int64_t>& dims) {
  for (const auto* list : {&inputs_, &outputs_}) {
    for (const auto& info : *list) {
      if (info.name == name) {
        shapes_[name] = dims;
        return;
      }
    }
  }
  throw std::out_of_range("the graph has no input or output '" + name + "'");
}

std::string OnnxModelEditor::Serialize() const {
  return RewriteField(model_, kModelGraph, [&](std::string_view) { return SerializeGraph(); });
}

std::string OnnxModelEditor::SerializeGraph() const {
  // Constant nodes whose value is replaced, by node index.
  std::map<int, const std::string*> node_values;
  for (const auto& constant : constants_) {
    const auto it = replaced_.find(constant.name);
    if (constant.node >= 0 && it != replaced_.end()) node_values[constant.node] = &it->second;
  }
  ProtoWireWriter out;
  out.Reserve(graph_.size() + kSlackBytes);
  int node_index = 0;
  ProtoWireReader reader(graph_);
  while (reader.Next()) {
    if (reader.wire() != WireType::kLengthDelimited) {
      reader.Skip();
      out.Raw(reader.FieldBytes());
      continue;
    }
    const int field = reader.field();
    const std::string_view payload = reader.Bytes();
    if (field == kGraphNode) {
      const auto it = node_values.find(node_index++);
      if (it != node_values.end()) {
        out.Bytes(field, SerializeNode(payload, *it->second));
        continue;
      }
    } else if (field == kGraphInitializer) {
      const auto it = replaced_.find(OnnxTensor::Parse(payload).name());
      if (it != replaced_.end()) {
        out.Bytes(field, it->second);
        continue;
      }
    } else if (field == kGraphInput || field == kGraphOutput) {
      const auto it = shapes_.find(ValueInfoName(payload));
      if (it != shapes_.end()) {
        out.Bytes(field, RewriteValueInfo(payload, it->second));
        continue;
      }
    } else if (field == kGraphValueInfo && drop_value_info_) {
      continue;
    }
    out.Raw(reader.FieldBytes());
  }
  return out.Release();
}

std::string OnnxModelEditor::SerializeNode(std::string_view node,
                                           const std::string& tensor_bytes) const {
  return RewriteField(node, kNodeAttribute, [&](std::string_view attribute) {
    if (ConstantValue(attribute).empty()) return std::string(attribute);
    return RewriteField(attribute, kAttributeTensor,
                        [&](std::string_view) { return tensor_bytes; });
  });
}

}  // namespace dropd::perception
