#pragma once

// Removes layout noise from ONNX graphs converted from TFLite before OpenCV DNN loads them, in
// memory. The shipped FastDepth file (tflite2onnx of an NHWC model) wraps every convolution in
// chains of Transposes that cancel out, pads with a separate Pad node, and writes ReLU6 as
// Relu(x) - Relu(Relu(x) - 6): 165 Transposes, 19 Pads and 54 Subs around 38 Convs. OpenCV copies
// a whole feature map for every Transpose and cannot fuse the activation into the convolution
// across them, which cost about a third of FastDepth's time (docs/benchmarks.md, stop 14).
// Rewrites, each exact up to float rounding:
//   - consecutive Transposes become one (permutations composed); identity Transposes go;
//   - a zero constant Pad that pads only H and W, between two Transposes that cancel or straight
//     before a Conv, becomes the Conv's own padding;
//   - Relu(x) - Relu(Relu(x) - 6) becomes Clip(x, 0, 6), which OpenCV fuses into the Conv (its
//     ONNX importer, 4.6, reads Clip's bounds from attributes, so that is how it is written).
// Nodes that match no rule are copied byte for byte; a graph with no match comes back unchanged.

#include <string>

namespace dropd::perception {

struct OnnxGraphSimplification {
  std::string model;  // the serialized model, rewritten (or the input when nothing matched)
  int transposes_removed = 0;
  int pads_folded = 0;
  int relu6_fused = 0;
  int nodes_before = 0;
  int nodes_after = 0;

  bool changed() const { return transposes_removed + pads_folded + relu6_fused > 0; }
  std::string Summary() const;  // "351 -> 111 nodes: 164 transposes removed, ..."
};

class OnnxGraphSimplifier {
 public:
  struct Options {
    bool compose_transposes = true;  // merge / drop Transposes
    bool fold_pads = true;           // Pad (through cancelling Transposes) into Conv padding
    bool fuse_relu6 = true;          // Relu(x) - Relu(Relu(x) - 6) -> Clip(x, 0, 6)
    // Upper bound on rewrite passes (each pass applies every rule once per node); the shipped
    // FastDepth needs 3. Guards against a rule pair that would undo each other.
    int max_passes = 64;

    void Check() const;  // ConfigError naming "max_passes"
  };

  explicit OnnxGraphSimplifier(const Options& options);

  // `model` is a serialized ONNX model. Throws ProtoWireError when it is corrupt.
  OnnxGraphSimplification Simplify(const std::string& model) const;

 private:
  Options options_;
};

}  // namespace dropd::perception
