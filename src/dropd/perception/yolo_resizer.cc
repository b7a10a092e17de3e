#include "dropd/perception/yolo_resizer.h"

#include <array>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"
#include "dropd/core/regular_file.h"
#include "dropd/perception/onnx_model_editor.h"
#include "dropd/perception/proto_wire_reader.h"
#include "dropd/perception/tensor_utils.h"

namespace dropd::perception {
namespace {

constexpr std::array<int, 3> kStrides = {8, 16, 32};
constexpr int kNetworkStride = 32;  // sizes must be multiples of the coarsest stride
constexpr int kProtoStride = 4;     // prototypes are at 1/4 of the input resolution
constexpr int kImageChannels = 3;
constexpr std::uintmax_t kMaxModelBytes = std::uintmax_t{2} << 30;  // protobuf's own 2 GiB limit

std::string SizeText(cv::Size size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

int Cells(cv::Size size, int stride) { return (size.width / stride) * (size.height / stride); }

int Anchors(cv::Size size) {
  int n = 0;
  for (int s : kStrides) n += Cells(size, s);
  return n;
}

// numpy.allclose's tolerance, as the script compares constants.
bool Close(float a, float b) { return std::abs(a - b) <= 1e-8 + 1e-5 * std::abs(b); }

bool AllClose(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!Close(a[i], b[i])) return false;
  }
  return true;
}

// `rows` rows of N values each, row r filled with row_values[r].
std::vector<float> ConstantRows(const std::vector<float>& row_values, int n) {
  std::vector<float> out;
  out.reserve(row_values.size() * n);
  for (float v : row_values) out.insert(out.end(), n, v);
  return out;
}

// `rows` copies of `row`, one after another: a [1, rows, N] tensor in row-major order.
std::vector<float> RepeatRows(const std::vector<float>& row, int rows) {
  std::vector<float> out;
  out.reserve(row.size() * rows);
  for (int r = 0; r < rows; ++r) out.insert(out.end(), row.begin(), row.end());
  return out;
}

// The box normaliser's rows: x, y, x, y scale of the [x, y, w, h] boxes into [0, 1].
std::vector<float> NormaliserRows(cv::Size size) {
  const auto x = static_cast<float>(1.0 / size.width);
  const auto y = static_cast<float>(1.0 / size.height);
  return {x, y, x, y};
}

// What one anchor-sized ([1, rows, N]) float constant is, and its values at the new size.
struct Rewrite {
  enum Kind { kAnchorGrid, kStrideTable, kNormaliser } kind;
  std::vector<float> values;
};

Rewrite ClassifyAnchorConstant(const OnnxConstant& constant, cv::Size from, cv::Size to,
                               const std::string& name) {
  const std::vector<float> values = constant.tensor.Floats();
  const auto& dims = constant.tensor.dims();
  const int n_to = Anchors(to);
  if (dims[0] == 1 && dims[1] == 2 && AllClose(values, YoloResizer::AnchorGrid(from))) {
    return {Rewrite::kAnchorGrid, YoloResizer::AnchorGrid(to)};
  }
  if (dims[0] == 1 && dims[1] == 4) {
    // The decoder multiplies all four box rows by the stride, so the table is repeated per row.
    if (AllClose(values, RepeatRows(YoloResizer::StrideTable(from), 4))) {
      return {Rewrite::kStrideTable, RepeatRows(YoloResizer::StrideTable(to), 4)};
    }
    if (AllClose(values, ConstantRows(NormaliserRows(from), Anchors(from)))) {
      return {Rewrite::kNormaliser, ConstantRows(NormaliserRows(to), n_to)};
    }
  }
  throw ModelError(name, "unrecognised anchor-sized constant '" + constant.name + "' of shape " +
                             ShapeToString(dims) +
                             " (neither the anchor grid, the stride table nor the box normaliser "
                             "of a YOLOv8-seg decoder at " +
                             SizeText(from) + ")");
}

cv::Size NhwcInputSize(const OnnxModelEditor& editor, const std::string& name) {
  const auto& inputs = editor.inputs();
  if (inputs.size() != 1) {
    throw ModelError(name, "has " + std::to_string(inputs.size()) +
                               " inputs; a YOLO-seg model takes exactly one image");
  }
  const auto& s = inputs[0].shape;
  if (s.size() != 4 || s[0] != 1 || s[1] <= 0 || s[2] <= 0 || s[3] != kImageChannels) {
    throw ModelError(name, "input " + inputs[0].ToString() +
                               " is not DropD's NHWC YOLO-seg layout [1,H,W,3] (only that "
                               "layout can be resized; export other models at the size you need)");
  }
  const cv::Size size(static_cast<int>(s[2]), static_cast<int>(s[1]));
  if (size.width % kNetworkStride != 0 || size.height % kNetworkStride != 0) {
    throw ModelError(name, "input size " + SizeText(size) + " is not a multiple of 32");
  }
  return size;
}

// Index of the [1,C,N] predictions and of the [1,H/4,W/4,nm] prototypes, or a ModelError.
std::pair<int, int> HeadOutputs(const OnnxModelEditor& editor, cv::Size from,
                                const std::string& name) {
  const auto& outputs = editor.outputs();
  const std::string expected = "expected the YOLOv8-seg head: predictions [1,C," +
                               std::to_string(Anchors(from)) + "] and prototypes [1," +
                               std::to_string(from.height / kProtoStride) + "," +
                               std::to_string(from.width / kProtoStride) + ",nm]";
  if (outputs.size() != 2) {
    throw ModelError(name, "has " + std::to_string(outputs.size()) + " outputs; " + expected);
  }
  const int pred = outputs[0].shape.size() == 3 ? 0 : 1;
  const auto& p = outputs[pred].shape;
  const auto& q = outputs[1 - pred].shape;
  if (p.size() != 3 || p[2] != Anchors(from) || q.size() != 4 ||
      q[1] != from.height / kProtoStride || q[2] != from.width / kProtoStride) {
    throw ModelError(name,
                     expected + "; got " + outputs[0].ToString() + " and " + outputs[1].ToString());
  }
  return {pred, 1 - pred};
}

// The Reshape shape constants: the cell counts (6400/1600/400) and anchor count (8400) are the
// last element; only that one is mapped, so a shape entry that happens to equal a cell count
// elsewhere (a channel count) is never touched.
int RewriteReshapeShapes(OnnxModelEditor* editor, cv::Size from, cv::Size to) {
  std::map<int64_t, int64_t> count_map;
  for (int s : kStrides) count_map[Cells(from, s)] = Cells(to, s);
  count_map[Anchors(from)] = Anchors(to);
  std::set<std::string> shape_inputs;
  for (const auto& node : editor->nodes()) {
    if (node.op_type == "Reshape" && node.inputs.size() == 2) shape_inputs.insert(node.inputs[1]);
  }
  int changed = 0;
  for (const auto& constant : editor->constants()) {
    if (shape_inputs.count(constant.name) == 0) continue;
    if (constant.tensor.data_type() != OnnxTensor::kInt64) continue;
    std::vector<int64_t> shape = constant.tensor.Int64s();
    if (shape.empty()) continue;
    const auto it = count_map.find(shape.back());
    if (it == count_map.end() || it->second == it->first) continue;
    shape.back() = it->second;
    editor->ReplaceConstant(constant.name, constant.tensor.Encode(constant.tensor.dims(), shape));
    ++changed;
  }
  return changed;
}

// The anchor-sized float constants of the box decoder; a ModelError unless all three kinds (the
// anchor grid, the stride table, the box normaliser) are found and nothing else is anchor-sized.
int RewriteDecoderConstants(OnnxModelEditor* editor, cv::Size from, cv::Size to,
                            const std::string& name) {
  std::set<int> kinds;
  std::vector<std::pair<std::string, std::string>> replacements;
  for (const auto& constant : editor->constants()) {
    const auto& dims = constant.tensor.dims();
    if (constant.tensor.data_type() != OnnxTensor::kFloat || dims.size() != 3 ||
        dims[2] != Anchors(from)) {
      continue;
    }
    Rewrite rewrite = ClassifyAnchorConstant(constant, from, to, name);
    kinds.insert(rewrite.kind);
    const std::vector<int64_t> new_dims = {dims[0], dims[1], Anchors(to)};
    replacements.emplace_back(constant.name, constant.tensor.Encode(new_dims, rewrite.values));
  }
  const char* missing = kinds.count(Rewrite::kAnchorGrid) == 0    ? "anchor grid [1,2,N]"
                        : kinds.count(Rewrite::kStrideTable) == 0 ? "stride table [1,4,N]"
                        : kinds.count(Rewrite::kNormaliser) == 0  ? "box normaliser [1,4,N]"
                                                                  : nullptr;
  if (missing != nullptr) {
    throw ModelError(name, std::string("is not a YOLO-seg model DropD knows how to resize: no ") +
                               missing + " constant for " + std::to_string(Anchors(from)) +
                               " anchors found");
  }
  for (auto& [constant, bytes] : replacements) editor->ReplaceConstant(constant, std::move(bytes));
  return static_cast<int>(replacements.size());
}

}  // namespace

void YoloResizeOptions::Check(const std::string& width_key, const std::string& height_key) const {
  CheckIntRange(width_key, width, kNetworkStride, kMaxNetworkInputSide);
  CheckIntRange(height_key, height, kNetworkStride, kMaxNetworkInputSide);
  if (width % kNetworkStride != 0) {
    throw ConfigError(width_key, "must be a multiple of 32 (YOLO's largest stride), got " +
                                     std::to_string(width));
  }
  if (height % kNetworkStride != 0) {
    throw ConfigError(height_key, "must be a multiple of 32 (YOLO's largest stride), got " +
                                      std::to_string(height));
  }
}

std::string YoloResizeResult::Summary() const {
  return SizeText(from) + " (" + std::to_string(from_anchors) + " anchors) -> " + SizeText(to) +
         " (" + std::to_string(to_anchors) + " anchors), " + std::to_string(constants_rewritten) +
         " constants rewritten";
}

YoloResizer::YoloResizer(Options options) : options_(options) { options_.Check(); }

std::vector<float> YoloResizer::AnchorGrid(cv::Size size) {
  std::vector<float> xs;
  std::vector<float> ys;
  for (int s : kStrides) {
    for (int y = 0; y < size.height / s; ++y) {
      for (int x = 0; x < size.width / s; ++x) {
        xs.push_back(static_cast<float>(x + 0.5));
        ys.push_back(static_cast<float>(y + 0.5));
      }
    }
  }
  xs.insert(xs.end(), ys.begin(), ys.end());
  return xs;
}

std::vector<float> YoloResizer::StrideTable(cv::Size size) {
  std::vector<float> out;
  for (int s : kStrides) out.insert(out.end(), Cells(size, s), static_cast<float>(s));
  return out;
}

YoloResizeResult YoloResizer::Resize(std::string model, const std::string& name) const {
  YoloResizeResult result;
  result.to = cv::Size(options_.width, options_.height);
  try {
    OnnxModelEditor editor(std::move(model));
    result.from = NhwcInputSize(editor, name);
    result.from_anchors = Anchors(result.from);
    result.to_anchors = Anchors(result.to);
    const auto [pred, protos] = HeadOutputs(editor, result.from, name);
    if (result.from == result.to) {
      result.model = editor.Serialize();  // nothing edited: the original bytes
      return result;
    }
    const int reshapes = RewriteReshapeShapes(&editor, result.from, result.to);
    if (reshapes == 0) {
      throw ModelError(name,
                       "is not a YOLO-seg model DropD knows how to resize: no Reshape shape holds "
                       "a cell or anchor count of the " +
                           SizeText(result.from) + " head");
    }
    result.constants_rewritten =
        reshapes + RewriteDecoderConstants(&editor, result.from, result.to, name);
    editor.SetShape(editor.inputs()[0].name,
                    {1, result.to.height, result.to.width, kImageChannels});
    editor.SetShape(editor.outputs()[pred].name, {-1, -1, result.to_anchors});
    editor.SetShape(editor.outputs()[protos].name,
                    {-1, result.to.height / kProtoStride, result.to.width / kProtoStride, -1});
    // Intermediate shapes recorded for the old size would now be wrong.
    editor.DropValueInfo();
    result.model = editor.Serialize();
  } catch (const ProtoWireError& e) {
    throw ModelError(name,
                     std::string("not a valid ONNX file (truncated or corrupt: ") + e.what() + ")");
  }
  return result;
}

YoloResizeResult YoloResizer::ResizeFile(const std::string& path) const {
  return Resize(ReadRegularFile(path, kMaxModelBytes), path);
}

}  // namespace dropd::perception
