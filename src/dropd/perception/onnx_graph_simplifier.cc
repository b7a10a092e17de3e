#include "dropd/perception/onnx_graph_simplifier.h"

#include <functional>
#include <map>
#include <set>
#include <string_view>
#include <vector>

#include "dropd/core/errors.h"
#include "dropd/perception/onnx_graph_node.h"
#include "dropd/perception/onnx_model_editor.h"
#include "dropd/perception/onnx_proto_fields.h"
#include "dropd/perception/proto_wire_reader.h"
#include "dropd/perception/proto_wire_writer.h"

namespace dropd::perception {
namespace {

constexpr int kRank = 4;  // the rules handle NCHW tensors (2D convolutions) only

using Perm = std::vector<int64_t>;
using Node = OnnxGraphNode;

bool IsIdentity(const Perm& perm) {
  for (std::size_t i = 0; i < perm.size(); ++i) {
    if (perm[i] != static_cast<int64_t>(i)) return false;
  }
  return true;
}

// Transpose(Transpose(x, first), second) == Transpose(x, Compose(first, second)).
Perm Compose(const Perm& first, const Perm& second) {
  Perm out;
  for (int64_t axis : second) out.push_back(first[static_cast<std::size_t>(axis)]);
  return out;
}

bool ValidPerm(const Perm& perm) {
  if (perm.size() != kRank) return false;
  std::set<int64_t> axes(perm.begin(), perm.end());
  return axes.size() == kRank && *axes.begin() == 0 && *axes.rbegin() == kRank - 1;
}

// The working graph: nodes in file order plus who produces and who reads each value.
struct SimplifierGraph {
  std::vector<Node> nodes;
  std::map<std::string, const OnnxTensor*> constants;
  std::set<std::string> graph_outputs;
  std::map<std::string, int> producer;
  std::map<std::string, std::vector<int>> readers;

  void Index() {
    producer.clear();
    readers.clear();
    for (int i = 0; i < static_cast<int>(nodes.size()); ++i) {
      const Node& n = nodes[static_cast<std::size_t>(i)];
      if (n.removed) continue;
      for (const auto& o : n.out) producer[o] = i;
      for (const auto& x : n.in) readers[x].push_back(i);
    }
  }
  Node* Producer(const std::string& value) {
    const auto it = producer.find(value);
    return it == producer.end() ? nullptr : &nodes[static_cast<std::size_t>(it->second)];
  }
  // Readers of `value`, a graph output counting as one more.
  std::size_t Uses(const std::string& value) const {
    const auto it = readers.find(value);
    return (it == readers.end() ? 0 : it->second.size()) + graph_outputs.count(value);
  }
  bool SingleUse(const Node* n) const { return n && n->out.size() == 1 && Uses(n->out[0]) == 1; }
  void Rewire(const std::string& from, const std::string& to) {
    for (Node& n : nodes) {
      for (auto& x : n.in) {
        if (x == from) {
          x = to;
          n.edited = true;
        }
      }
    }
  }
  // The constant float scalar `value` names, if it is one.
  bool FloatScalar(const std::string& value, float* out) const {
    const auto it = constants.find(value);
    if (it == constants.end() || it->second->data_type() != OnnxTensor::kFloat) return false;
    const std::vector<float> v = it->second->Floats();
    if (v.size() != 1) return false;
    *out = v[0];
    return true;
  }
  bool Int64s(const std::string& value, std::vector<int64_t>* out) const {
    const auto it = constants.find(value);
    if (it == constants.end() || it->second->data_type() != OnnxTensor::kInt64) return false;
    *out = it->second->Int64s();
    return true;
  }
};

bool IsTranspose(const Node* n) {
  return n && !n->removed && n->op == "Transpose" && n->ints.count("perm") &&
         ValidPerm(n->ints.at("perm"));
}

// Transpose(Transpose(x)) -> Transpose(x) when the inner one has no other reader.
bool ComposeTransposes(SimplifierGraph* g, Node* n) {
  if (!IsTranspose(n)) return false;
  Node* inner = g->Producer(n->in[0]);
  if (!IsTranspose(inner) || !g->SingleUse(inner)) return false;
  n->SetInts("perm", Compose(inner->ints.at("perm"), n->ints.at("perm")));
  n->in[0] = inner->in[0];
  inner->removed = true;
  return true;
}

bool DropIdentityTranspose(SimplifierGraph* g, Node* n) {
  if (!IsTranspose(n) || !IsIdentity(n->ints.at("perm")) || g->graph_outputs.count(n->out[0]))
    return false;
  n->removed = true;
  g->Rewire(n->out[0], n->in[0]);
  return true;
}

// Pads of a zero constant Pad node (begin[4], end[4]), or false if it is not one.
bool ZeroConstantPads(const SimplifierGraph& g, const Node& pad, std::vector<int64_t>* pads) {
  if (pad.op != "Pad" || pad.in.size() < 2) return false;
  const auto mode = pad.strings.find("mode");
  if (mode != pad.strings.end() && mode->second != "constant") return false;
  if (!g.Int64s(pad.in[1], pads) || pads->size() != 2 * kRank) return false;
  for (int64_t p : *pads) {
    if (p < 0) return false;
  }
  float value = 0.0f;
  return pad.in.size() < 3 || pad.in[2].empty() ||
         (g.FloatScalar(pad.in[2], &value) && value == 0.0f);
}

// Conv(Transpose(Pad(Transpose(x, p)), q)) with p then q the identity, or Conv(Pad(x)), where the
// Pad adds zeros to H and W of x only -> Conv(x) with larger padding.
bool FoldPadIntoConv(SimplifierGraph* g, Node* conv) {
  if (conv->removed || conv->op != "Conv" || conv->in.empty()) return false;
  const auto auto_pad = conv->strings.find("auto_pad");
  if (auto_pad != conv->strings.end() && auto_pad->second != "NOTSET") return false;
  Node* after = g->Producer(conv->in[0]);
  Node* pad = after;
  Node* before = nullptr;
  if (IsTranspose(after) && g->SingleUse(after)) {
    pad = g->Producer(after->in[0]);
    before = pad ? g->Producer(pad->in[0]) : nullptr;
    if (!IsTranspose(before) || !g->SingleUse(before) ||
        !IsIdentity(Compose(before->ints.at("perm"), after->ints.at("perm"))))
      return false;
  } else {
    after = nullptr;
  }
  std::vector<int64_t> pads;
  if (!pad || pad->removed || !g->SingleUse(pad) || !ZeroConstantPads(*g, *pad, &pads))
    return false;
  // Axis i of the padded tensor is axis perm[i] of x.
  const Perm perm = before ? before->ints.at("perm") : Perm{0, 1, 2, 3};
  std::vector<int64_t> on_x(2 * kRank, 0);
  for (std::size_t i = 0; i < kRank; ++i) {
    on_x[static_cast<std::size_t>(perm[i])] = pads[i];
    on_x[kRank + static_cast<std::size_t>(perm[i])] = pads[kRank + i];
  }
  if (on_x[0] || on_x[1] || on_x[kRank] || on_x[kRank + 1]) return false;  // N or C padded
  std::vector<int64_t> conv_pads =
      conv->ints.count("pads") ? conv->ints.at("pads") : std::vector<int64_t>(kRank, 0);
  if (conv_pads.size() != kRank) return false;
  conv_pads[0] += on_x[2];  // H begin
  conv_pads[1] += on_x[3];  // W begin
  conv_pads[2] += on_x[kRank + 2];
  conv_pads[3] += on_x[kRank + 3];
  conv->SetInts("pads", conv_pads);
  conv->in[0] = before ? before->in[0] : pad->in[0];
  for (Node* n : {before, pad, after}) {
    if (n) n->removed = true;
  }
  return true;
}

// u = Sub(r, Relu(Sub(r, 6))) with r = Relu(x), each intermediate read once -> u = Clip(x, 0, 6).
bool FuseRelu6(SimplifierGraph* g, Node* r) {
  if (r->removed || r->op != "Relu" || r->out.size() != 1 || g->Uses(r->out[0]) != 2) return false;
  Node* s = nullptr;
  Node* u = nullptr;
  for (int i : g->readers.at(r->out[0])) {
    Node* reader = &g->nodes[static_cast<std::size_t>(i)];
    float bound = 0.0f;
    if (reader->op == "Sub" && reader->in.size() == 2 && reader->in[0] == r->out[0]) {
      if (g->FloatScalar(reader->in[1], &bound) && bound == Node::kRelu6Bound) {
        s = reader;
      } else {
        u = reader;
      }
    }
  }
  if (!s || !u || s == u || !g->SingleUse(s)) return false;
  Node* t = &g->nodes[static_cast<std::size_t>(g->readers.at(s->out[0]).front())];
  if (t->op != "Relu" || !g->SingleUse(t) || u->in[1] != t->out[0]) return false;
  u->clip = true;
  u->edited = true;
  u->in = {r->in[0]};
  for (Node* n : {r, s, t}) n->removed = true;
  return true;
}

std::string GraphBytes(std::string_view graph, const std::vector<Node>& nodes) {
  ProtoWireWriter out;
  out.Reserve(graph.size());
  bool nodes_written = false;
  ProtoWireReader reader(graph);
  while (reader.Next()) {
    const int field = reader.field();
    reader.Skip();
    if (field == kGraphNode) {
      if (!nodes_written) {
        for (const Node& n : nodes) {
          if (!n.removed) out.Bytes(kGraphNode, n.Serialize());
        }
      }
      nodes_written = true;
    } else if (field != kGraphValueInfo) {  // intermediate shapes may name removed values
      out.Raw(reader.FieldBytes());
    }
  }
  return out.Release();
}

std::string ModelBytes(const std::string& model, const std::vector<Node>& nodes) {
  ProtoWireWriter out;
  out.Reserve(model.size());
  ProtoWireReader reader(model);
  while (reader.Next()) {
    if (reader.field() == kModelGraph && reader.wire() == WireType::kLengthDelimited) {
      out.Bytes(kModelGraph, GraphBytes(reader.Bytes(), nodes));
    } else {
      reader.Skip();
      out.Raw(reader.FieldBytes());
    }
  }
  return out.Release();
}

}  // namespace

std::string OnnxGraphSimplification::Summary() const {
  return std::to_string(nodes_before) + " -> " + std::to_string(nodes_after) +
         " nodes: " + std::to_string(transposes_removed) + " transposes removed, " +
         std::to_string(pads_folded) + " pads folded into convolutions, " +
         std::to_string(relu6_fused) + " ReLU6 fused";
}

void OnnxGraphSimplifier::Options::Check() const {
  if (max_passes < 1) throw ConfigError("max_passes", "must be >= 1");
}

OnnxGraphSimplifier::OnnxGraphSimplifier(const Options& options) : options_(options) {
  options_.Check();
}

OnnxGraphSimplification OnnxGraphSimplifier::Simplify(const std::string& model) const {
  const OnnxModelEditor editor(model);
  SimplifierGraph g;
  for (const OnnxNode& node : editor.nodes()) g.nodes.push_back(Node::Parse(node));
  for (const OnnxConstant& c : editor.constants()) g.constants[c.name] = &c.tensor;
  for (const TensorInfo& o : editor.outputs()) g.graph_outputs.insert(o.name);
  std::vector<bool (*)(SimplifierGraph*, Node*)> rules;
  if (options_.compose_transposes) {
    rules.push_back(ComposeTransposes);
    rules.push_back(DropIdentityTranspose);
  }
  if (options_.fold_pads) rules.push_back(FoldPadIntoConv);
  if (options_.fuse_relu6) rules.push_back(FuseRelu6);
  OnnxGraphSimplification result;
  const auto count = [&g](const char* op) {
    int n = 0;
    for (const Node& node : g.nodes) n += !node.removed && !node.clip && node.op == op ? 1 : 0;
    return n;
  };
  const int transposes = count("Transpose");
  const int pads = count("Pad");
  result.nodes_before = static_cast<int>(g.nodes.size());
  g.Index();
  for (int pass = 0; pass < options_.max_passes; ++pass) {
    bool changed = false;
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
      for (const auto rule : rules) {
        if (g.nodes[i].removed || !rule(&g, &g.nodes[i])) continue;
        g.Index();  // the rule removed or rewired nodes
        changed = true;
      }
    }
    if (!changed) break;
  }
  result.transposes_removed = transposes - count("Transpose");
  result.pads_folded = pads - count("Pad");
  for (const Node& n : g.nodes) {
    result.relu6_fused += !n.removed && n.clip ? 1 : 0;
    result.nodes_after += n.removed ? 0 : 1;
  }
  result.model = result.changed() ? ModelBytes(model, g.nodes) : model;
  return result;
}

}  // namespace dropd::perception
