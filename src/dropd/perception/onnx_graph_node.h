#pragma once

// One ONNX graph node as OnnxGraphSimplifier edits it: op type, name, value names and the INTS /
// STRING attributes decoded, the original NodeProto bytes kept. Serialize() writes the node back:
// verbatim when it was not edited, otherwise its original fields in their order with the current
// inputs, outputs and edited attributes in place of the old ones.

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "dropd/perception/onnx_model_editor.h"

namespace dropd::perception {

struct OnnxGraphNode {
  // ReLU6's upper bound, the value a Clip node written by Serialize() clips to.
  static constexpr float kRelu6Bound = 6.0f;

  std::string op;
  std::string name;
  std::vector<std::string> in;
  std::vector<std::string> out;
  std::map<std::string, std::vector<int64_t>> ints;  // INTS attributes (current values)
  std::map<std::string, std::string> strings;        // STRING attributes
  std::set<std::string> edited_ints;                 // attributes to write anew
  std::string_view bytes;                            // the original NodeProto
  bool edited = false;                               // inputs, outputs or attributes changed
  bool removed = false;                              // left out of the graph
  // Rewritten into Clip(in[0]) to [0, kRelu6Bound], bounds as attributes: OpenCV 4.6's importer
  // reads them only from there, whatever the opset.
  bool clip = false;

  // Throws ProtoWireError for corrupt attributes. `source.bytes` must outlive the node.
  static OnnxGraphNode Parse(const OnnxNode& source);
  void SetInts(const std::string& key, std::vector<int64_t> values);
  std::string Serialize() const;
};

}  // namespace dropd::perception
