#include "dropd/perception/onnx_graph_node.h"

#include <cstring>

#include "dropd/perception/onnx_proto_fields.h"
#include "dropd/perception/proto_wire_reader.h"
#include "dropd/perception/proto_wire_writer.h"

namespace dropd::perception {
namespace {

void ParseAttribute(std::string_view bytes, OnnxGraphNode* node) {
  std::string name;
  std::vector<int64_t> ints;
  std::string text;
  ProtoWireReader reader(bytes);
  while (reader.Next()) {
    if (reader.field() == kAttributeName && reader.wire() == WireType::kLengthDelimited) {
      name = std::string(reader.Bytes());
    } else if (reader.field() == kAttributeString && reader.wire() == WireType::kLengthDelimited) {
      text = std::string(reader.Bytes());
    } else if (reader.field() == kAttributeInts && reader.wire() == WireType::kVarint) {
      ints.push_back(static_cast<int64_t>(reader.Varint()));
    } else if (reader.field() == kAttributeInts) {  // packed
      for (uint64_t v : ProtoWireReader::PackedVarints(reader.Bytes()))
        ints.push_back(static_cast<int64_t>(v));
    } else {
      reader.Skip();
    }
  }
  if (!ints.empty()) node->ints[name] = ints;
  if (!text.empty()) node->strings[name] = text;
}

std::string IntsAttribute(const std::string& name, const std::vector<int64_t>& values) {
  ProtoWireWriter out;
  out.Bytes(kAttributeName, name);
  for (int64_t v : values) out.Varint(kAttributeInts, static_cast<uint64_t>(v));
  out.Varint(kAttributeType, kAttributeTypeInts);
  return out.Release();
}

std::string FloatAttribute(const std::string& name, float value) {
  uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof(bits));
  ProtoWireWriter out;
  out.Bytes(kAttributeName, name);
  out.Fixed32(kAttributeFloat, bits);
  out.Varint(kAttributeType, kAttributeTypeFloat);
  return out.Release();
}

std::string ClipNode(const OnnxGraphNode& n) {
  ProtoWireWriter out;
  out.Bytes(kNodeInput, n.in[0]);
  for (const auto& o : n.out) out.Bytes(kNodeOutput, o);
  if (!n.name.empty()) out.Bytes(kNodeName, n.name);
  out.Bytes(kNodeOpType, "Clip");
  out.Bytes(kNodeAttribute, FloatAttribute("min", 0.0f));
  out.Bytes(kNodeAttribute, FloatAttribute("max", OnnxGraphNode::kRelu6Bound));
  return out.Release();
}

std::string AttributeName(std::string_view attribute) {
  ProtoWireReader reader(attribute);
  while (reader.Next()) {
    if (reader.field() == kAttributeName && reader.wire() == WireType::kLengthDelimited)
      return std::string(reader.Bytes());
    reader.Skip();
  }
  return "";
}

}  // namespace

OnnxGraphNode OnnxGraphNode::Parse(const OnnxNode& source) {
  OnnxGraphNode node;
  node.op = source.op_type;
  node.in = source.inputs;
  node.out = source.outputs;
  node.bytes = source.bytes;
  ProtoWireReader reader(source.bytes);
  while (reader.Next()) {
    if (reader.field() == kNodeName && reader.wire() == WireType::kLengthDelimited) {
      node.name = std::string(reader.Bytes());
    } else if (reader.field() == kNodeAttribute && reader.wire() == WireType::kLengthDelimited) {
      ParseAttribute(reader.Bytes(), &node);
    } else {
      reader.Skip();
    }
  }
  return node;
}

void OnnxGraphNode::SetInts(const std::string& key, std::vector<int64_t> values) {
  ints[key] = std::move(values);
  edited_ints.insert(key);
  edited = true;
}

// The node's original fields in their order, with its current inputs, outputs and edited
// attributes in place of the old ones (edited attributes it did not have are appended).
std::string OnnxGraphNode::Serialize() const {
  if (clip) return ClipNode(*this);
  if (!edited) return std::string(bytes);
  ProtoWireWriter writer;
  bool inputs_written = false;
  bool outputs_written = false;
  std::set<std::string> attributes_written;
  ProtoWireReader reader(bytes);
  while (reader.Next()) {
    const bool message = reader.wire() == WireType::kLengthDelimited;
    const int field = reader.field();
    if ((field == kNodeInput || field == kNodeOutput) && message) {
      reader.Skip();
      bool& written = field == kNodeInput ? inputs_written : outputs_written;
      if (!written) {
        for (const auto& name : field == kNodeInput ? in : out) writer.Bytes(field, name);
      }
      written = true;
    } else if (field == kNodeAttribute && message) {
      const std::string name = AttributeName(reader.Bytes());
      if (edited_ints.count(name)) {
        writer.Bytes(kNodeAttribute, IntsAttribute(name, ints.at(name)));
        attributes_written.insert(name);
      } else {
        writer.Raw(reader.FieldBytes());
      }
    } else {
      reader.Skip();
      writer.Raw(reader.FieldBytes());
    }
  }
  for (const auto& name : edited_ints) {
    if (!attributes_written.count(name))
      writer.Bytes(kNodeAttribute, IntsAttribute(name, ints.at(name)));
  }
  return writer.Release();
}

}  // namespace dropd::perception
