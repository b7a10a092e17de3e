// OnnxGraphSimplifier on the shipped models: the simplified graphs compute what the files compute
// (OpenCV DNN, real frames), the rewrites it reports are the ones FastDepth needs, and nodes it
// does not edit are written back byte for byte.

#include <gtest/gtest.h>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include <fstream>
#include <iterator>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/onnx_graph_node.h"
#include "dropd/perception/onnx_graph_simplifier.h"
#include "dropd/perception/onnx_model_editor.h"
#include "dropd/perception/opencv_dnn_backend.h"
#include "perception/perception_test_util.h"

namespace dropd::perception {
namespace {

// Reordered float sums (ReLU6 as one clip, padding inside the convolution) change outputs at the
// float-rounding level only; a wrong rewrite (a bad permutation, padding on the wrong side) moves
// them by O(1) of their range.
constexpr double kRelativeTolerance = 1e-4;

std::string ReadBytes(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

OpencvDnnBackend LoadBackend(const std::filesystem::path& model, bool simplify) {
  BackendOptions options;
  options.simplify_graph = simplify;
  OpencvDnnBackend backend(options);
  backend.Load(model.string());
  return backend;
}

// Max |a - b| over every output, relative to the largest |a|.
double MaxRelativeDifference(const std::vector<cv::Mat>& a, const std::vector<cv::Mat>& b) {
  EXPECT_EQ(a.size(), b.size());
  double diff = 0.0;
  double range = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    EXPECT_EQ(a[i].total(), b[i].total());
    diff = std::max(diff, cv::norm(a[i].reshape(1, 1), b[i].reshape(1, 1), cv::NORM_INF));
    range = std::max(range, cv::norm(a[i].reshape(1, 1), cv::NORM_INF));
  }
  EXPECT_GT(range, 0.0);
  return diff / std::max(range, 1e-12);
}

TEST(OnnxGraphSimplifierTest, FastDepthLosesItsLayoutNoise) {
  DROPD_REQUIRE_MODEL(model, kFastDepthModel);
  const OnnxGraphSimplification s = OnnxGraphSimplifier({}).Simplify(ReadBytes(model));
  std::cout << "[ simplify ] " << s.Summary() << "\n";
  EXPECT_EQ(s.nodes_before, 351);
  EXPECT_EQ(s.pads_folded, 19);          // every Pad sits before a Conv
  EXPECT_EQ(s.relu6_fused, 27);          // 27 x (2 Relu + 2 Sub) -> 27 Clip
  EXPECT_EQ(s.transposes_removed, 164);  // one is left: the NHWC output before the Reshape
  EXPECT_EQ(s.nodes_after, 38 + 27 + 11 + 5 + 3 + 1 + 1 + 1);  // Conv Clip Relu Resize Add ...
  // The rewrite is a valid model DropD can read back.
  const OnnxModelEditor editor(s.model);
  EXPECT_EQ(static_cast<int>(editor.nodes().size()), s.nodes_after);
}

TEST(OnnxGraphSimplifierTest, SimplifiedFastDepthComputesTheSameDepthOnRealFrames) {
  DROPD_REQUIRE_MODEL(model, kFastDepthModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  OpencvDnnBackend original = LoadBackend(model, false);
  OpencvDnnBackend simplified = LoadBackend(model, true);
  for (int index : {0, 20, 36}) {
    const io::InputFrame frame = testing::LoadTumFrame(clip, index);
    ASSERT_FALSE(frame.image.empty());
    const cv::Mat blob = cv::dnn::blobFromImage(frame.image, 1.0 / 255.0, cv::Size(224, 224),
                                                cv::Scalar(), /*swapRB=*/true);
    const double diff = MaxRelativeDifference(original.Run({blob}), simplified.Run({blob}));
    std::cout << "[ simplify ] FastDepth frame " << index << ": max relative difference " << diff
              << "\n";
    EXPECT_LE(diff, kRelativeTolerance) << "frame " << index;
  }
}

TEST(OnnxGraphSimplifierTest, SimplifiedYoloComputesTheSameOutputs) {
  DROPD_REQUIRE_MODEL(model, kYoloSegModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  OpencvDnnBackend original = LoadBackend(model, false);
  OpencvDnnBackend simplified = LoadBackend(model, true);
  const io::InputFrame frame = testing::LoadTumFrame(clip, 10);
  ASSERT_FALSE(frame.image.empty());
  cv::Mat rgb;
  cv::resize(frame.image, rgb, cv::Size(640, 640));
  rgb.convertTo(rgb, CV_32FC3, 1.0 / 255.0);
  const int shape[] = {1, 640, 640, 3};  // the file's NHWC input
  const cv::Mat blob(4, shape, CV_32F, rgb.data);
  EXPECT_LE(MaxRelativeDifference(original.Run({blob}), simplified.Run({blob})),
            kRelativeTolerance);
}

TEST(OnnxGraphSimplifierTest, RuleSubsetsKeepFastDepthExact) {
  // Rules also work without each other (Pads here sit between Transposes, so folding them needs
  // the Transposes composed first; ReLU6 stands alone); a rule that broke the graph for another's
  // pattern would show here.
  DROPD_REQUIRE_MODEL(model, kFastDepthModel);
  const std::string bytes = ReadBytes(model);
  const cv::Mat blob =
      cv::dnn::blobFromImage(cv::Mat(224, 224, CV_8UC3, cv::Scalar(90, 140, 200)), 1.0 / 255.0);
  OpencvDnnBackend reference = LoadBackend(model, false);
  const std::vector<cv::Mat> expected = reference.Run({blob});
  BackendOptions plain;
  plain.simplify_graph = false;
  for (int subset = 0; subset < 4; ++subset) {
    OnnxGraphSimplifier::Options options;
    options.compose_transposes = subset == 0 || subset == 1;
    options.fold_pads = subset == 1 || subset == 3;
    options.fuse_relu6 = subset == 2;
    const OnnxGraphSimplification s = OnnxGraphSimplifier(options).Simplify(bytes);
    EXPECT_EQ(s.changed(), subset != 3) << subset;  // no Pad is next to a Conv in the file
    EXPECT_EQ(s.pads_folded, subset == 1 ? 19 : 0) << subset;
    OpencvDnnBackend backend(plain);
    backend.LoadFromMemory("subset " + std::to_string(subset), s.model);
    EXPECT_LE(MaxRelativeDifference(expected, backend.Run({blob})), kRelativeTolerance) << subset;
  }
}

TEST(OnnxGraphSimplifierTest, UneditedNodesSerializeToTheirOriginalBytes) {
  DROPD_REQUIRE_MODEL(model, kFastDepthModel);
  const std::string bytes = ReadBytes(model);
  const OnnxModelEditor editor(bytes);
  int checked = 0;
  for (const OnnxNode& source : editor.nodes()) {
    OnnxGraphNode node = OnnxGraphNode::Parse(source);
    node.edited = true;  // forces the field-by-field rewrite with unchanged values
    ASSERT_EQ(node.Serialize(), std::string(source.bytes)) << source.op_type;
    ++checked;
  }
  EXPECT_EQ(checked, 351);
  // A graph with nothing to simplify comes back as it was.
  OnnxGraphSimplifier::Options none;
  none.compose_transposes = none.fold_pads = none.fuse_relu6 = false;
  EXPECT_EQ(OnnxGraphSimplifier(none).Simplify(bytes).model, bytes);
  none.max_passes = 0;
  EXPECT_THROW(OnnxGraphSimplifier{none}, ConfigError);
}

}  // namespace
}  // namespace dropd::perception
