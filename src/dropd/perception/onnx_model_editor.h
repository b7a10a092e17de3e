#pragma once

// Edits a serialized ONNX model (onnx.proto ModelProto) in place of libprotobuf: lists the graph's
// nodes, constants (initializers and Constant-node values) and declared inputs/outputs, replaces
// constants and declared shapes, and serializes the result. Everything not edited is copied
// verbatim, field by field, so an unedited model serializes to its original bytes and an edited
// one differs only in the edited messages (and the enclosing lengths).

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "dropd/perception/inference_backend.h"
#include "dropd/perception/onnx_tensor.h"

namespace dropd::perception {

struct OnnxNode {
  std::string op_type;
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;
  std::string_view bytes;  // the serialized NodeProto, inside the editor's model
};

// A constant tensor of the graph, named as the graph refers to it: an initializer's name, or the
// output of a Constant node (whose TensorProto carries its own, often empty, name).
struct OnnxConstant {
  std::string name;
  OnnxTensor tensor;
  int node = -1;  // index into nodes() for a Constant node, -1 for an initializer
};

class OnnxModelEditor {
 public:
  // Parses `model`; throws ProtoWireError if it is corrupt or has no graph.
  explicit OnnxModelEditor(std::string model);
  // Views into model_ would dangle in a copy.
  OnnxModelEditor(const OnnxModelEditor&) = delete;
  OnnxModelEditor& operator=(const OnnxModelEditor&) = delete;

  const std::vector<OnnxNode>& nodes() const { return nodes_; }
  const std::vector<OnnxConstant>& constants() const { return constants_; }
  // Declared graph inputs that are not initializers, and graph outputs, in file order.
  const std::vector<TensorInfo>& inputs() const { return inputs_; }
  const std::vector<TensorInfo>& outputs() const { return outputs_; }

  // Replaces constant `name` by a serialized TensorProto (OnnxTensor::Encode). Throws
  // std::out_of_range for an unknown name.
  void ReplaceConstant(const std::string& name, std::string tensor_bytes);
  // Sets the declared shape of graph input or output `name` (same rank; -1 keeps a dimension).
  void SetShape(const std::string& name, const std::vector<int64_t>& dims);
  // Drops GraphProto.value_info (intermediate shapes an edit may have made stale).
  void DropValueInfo() { drop_value_info_ = true; }

  std::string Serialize() const;

 private:
  void ParseGraph(std::string_view graph);
  void ParseNode(std::string_view bytes);
  std::string SerializeGraph() const;
  std::string SerializeNode(std::string_view node, const std::string& tensor_bytes) const;

  std::string model_;
  std::string_view graph_;
  std::vector<OnnxNode> nodes_;
  std::vector<OnnxConstant> constants_;
  std::vector<TensorInfo> inputs_;
  std::vector<TensorInfo> outputs_;
  std::map<std::string, std::string> replaced_;  // constant name -> new TensorProto bytes
  std::map<std::string, std::vector<int64_t>> shapes_;
  bool drop_value_info_ = false;
};

}  // namespace dropd::perception
