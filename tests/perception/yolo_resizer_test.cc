// YoloResizer on the shipped YOLOv8n-seg ONNX: the protobuf round trip is byte-identical, the
// rewritten model equals scripts/resize_yolo_onnx.py's byte for byte (when python3-onnx is there)
// and detects what the script's copy detects, YoloSegmenter rewrites the model in memory for
// segmentation.input_width/height, and bad sizes, other models and truncated files are errors
// that name the problem (never crashes).

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <functional>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/regular_file.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/onnx_model_editor.h"
#include "dropd/perception/yolo_resizer.h"
#include "dropd/perception/yolo_segmenter.h"
#include "perception/perception_test_util.h"

namespace dropd::perception {
namespace {

using ::dropd::testing::FrameFromImage;
using ::dropd::testing::ScratchDir;

constexpr std::uintmax_t kMaxBytes = std::uintmax_t{1} << 30;

std::string ReadModel(const std::filesystem::path& path) {
  return ReadRegularFile(path, kMaxBytes);
}

YoloResizeResult ResizeTo(const std::string& model, int width, int height) {
  YoloResizeOptions options;
  options.width = width;
  options.height = height;
  return YoloResizer(options).Resize(model, "test model");
}

bool PythonHasOnnx() {
  const std::string python = DROPD_PYTHON;
  return std::system((python + " -c 'import onnx' > /dev/null 2>&1").c_str()) == 0;
}

// The script's copy at W x H, or an empty path without python3-onnx.
std::filesystem::path PythonCopy(const std::filesystem::path& model, int width, int height) {
  if (!PythonHasOnnx()) return {};
  const auto output =
      ScratchDir() / ("python-" + std::to_string(width) + "x" + std::to_string(height) + ".onnx");
  const std::string command = std::string(DROPD_PYTHON) + " " + DROPD_SOURCE_DIR +
                              "/scripts/resize_yolo_onnx.py --input '" + model.string() +
                              "' --width " + std::to_string(width) + " --height " +
                              std::to_string(height) + " --output '" + output.string() +
                              "' > /dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return output;
}

#define DROPD_REQUIRE_PYTHON_COPY(path)                                             \
  if (path.empty()) {                                                               \
    const std::string message = std::string(DROPD_PYTHON) + " has no python3-onnx"; \
    if (::dropd::testing::InCi()) FAIL() << message;                                \
    GTEST_SKIP() << message;                                                        \
  }

const OnnxConstant& Constant(const OnnxModelEditor& editor, const std::string& name) {
  for (const auto& c : editor.constants()) {
    if (c.name == name) return c;
  }
  throw std::out_of_range(name);
}

TEST(YoloResizerTest, ProtobufRoundTripOfTheShippedModelIsByteIdentical) {
  DROPD_REQUIRE_MODEL(model_path, kYoloSegModel);
  const std::string model = ReadModel(model_path);
  OnnxModelEditor editor(model);
  EXPECT_EQ(editor.nodes().size(), 303u);
  EXPECT_EQ(editor.constants().size(), 266u);
  EXPECT_EQ(editor.Serialize(), model);
  // Re-encoding every FLOAT/INT64 constant and every declared shape with its own values goes
  // through all the encoders and must still give the original bytes.
  for (const auto& c : editor.constants()) {
    if (c.tensor.data_type() == OnnxTensor::kFloat) {
      editor.ReplaceConstant(c.name, c.tensor.Encode(c.tensor.dims(), c.tensor.Floats()));
    } else if (c.tensor.data_type() == OnnxTensor::kInt64) {
      editor.ReplaceConstant(c.name, c.tensor.Encode(c.tensor.dims(), c.tensor.Int64s()));
    }
  }
  for (const auto* list : {&editor.inputs(), &editor.outputs()}) {
    for (const auto& info : *list) editor.SetShape(info.name, info.shape);
  }
  EXPECT_EQ(editor.Serialize(), model);
  const YoloResizeResult same = ResizeTo(model, 640, 640);
  EXPECT_EQ(same.constants_rewritten, 0);
  EXPECT_EQ(same.model, model);
}

TEST(YoloResizerTest, RegeneratesTheSizeConstants) {
  DROPD_REQUIRE_MODEL(model_path, kYoloSegModel);
  const YoloResizeResult result = ResizeTo(ReadModel(model_path), 320, 256);
  EXPECT_EQ(result.from, cv::Size(640, 640));
  EXPECT_EQ(result.from_anchors, 8400);
  EXPECT_EQ(result.to_anchors, 1280 + 320 + 80);
  EXPECT_EQ(result.constants_rewritten, 12);  // 8 Reshape shapes, 2 grids, strides, normaliser
  EXPECT_EQ(result.Summary(),
            "640x640 (8400 anchors) -> 320x256 (1680 anchors), 12 constants rewritten");
  OnnxModelEditor editor(result.model);
  EXPECT_EQ(editor.inputs()[0].shape, (std::vector<int64_t>{1, 256, 320, 3}));
  EXPECT_EQ(editor.outputs()[0].shape, (std::vector<int64_t>{1, 116, 1680}));
  EXPECT_EQ(editor.outputs()[1].shape, (std::vector<int64_t>{1, 64, 80, 32}));
  EXPECT_EQ(Constant(editor, "c_486").tensor.Int64s(), (std::vector<int64_t>{1, 32, 1280}));
  EXPECT_EQ(Constant(editor, "c_526").tensor.Int64s(), (std::vector<int64_t>{1, 4, 16, 1680}));
  EXPECT_EQ(Constant(editor, "c_542").tensor.Floats(), YoloResizer::AnchorGrid({320, 256}));
  const std::vector<float> strides = Constant(editor, "c_556").tensor.Floats();
  ASSERT_EQ(strides.size(), 4u * 1680);
  EXPECT_EQ(strides[0], 8.0f);
  EXPECT_EQ(strides[1279], 8.0f);
  EXPECT_EQ(strides[1280], 16.0f);
  EXPECT_EQ(strides[1679], 32.0f);
  const std::vector<float> normaliser = Constant(editor, "c_558").tensor.Floats();
  EXPECT_EQ(normaliser[0], 1.0f / 320);
  EXPECT_EQ(normaliser[1680], 1.0f / 256);
  // The anchor grid: x fastest within a stride, then the next stride's cells.
  const std::vector<float> grid = YoloResizer::AnchorGrid({64, 32});
  ASSERT_EQ(grid.size(), 2u * (32 + 8 + 2));
  EXPECT_EQ(grid[7], 7.5f);       // x of cell (0, 7) at stride 8
  EXPECT_EQ(grid[8], 0.5f);       // x of cell (1, 0)
  EXPECT_EQ(grid[42 + 8], 1.5f);  // its y
}

TEST(YoloResizerTest, EqualsThePythonScriptsCopyByteForByte) {
  DROPD_REQUIRE_MODEL(model_path, kYoloSegModel);
  const std::string model = ReadModel(model_path);
  for (const cv::Size size : {cv::Size(320, 256), cv::Size(320, 320), cv::Size(416, 320)}) {
    const auto copy = PythonCopy(model_path, size.width, size.height);
    DROPD_REQUIRE_PYTHON_COPY(copy);
    EXPECT_TRUE(ResizeTo(model, size.width, size.height).model == ReadModel(copy)) << size;
  }
}

std::vector<Instance> Segment(YoloSegmenter::Options options, const cv::Mat& image) {
  YoloSegmenter segmenter(std::move(options));
  return segmenter.Segment(FrameFromImage(image));
}

TEST(YoloResizerTest, InMemoryResizeDetectsWhatThePythonCopyDetects) {
  DROPD_REQUIRE_MODEL(model_path, kYoloSegModel);
  DROPD_REQUIRE_SAMPLE(image_path, "messi5.jpg");
  const cv::Mat image = cv::imread(image_path.string());
  for (const cv::Size size : {cv::Size(320, 256), cv::Size(320, 320)}) {
    const auto copy = PythonCopy(model_path, size.width, size.height);
    DROPD_REQUIRE_PYTHON_COPY(copy);
    YoloSegmenter::Options python;
    python.model_path = copy.string();
    YoloSegmenter::Options in_memory;
    in_memory.model_path = model_path.string();
    in_memory.input_width = size.width;
    in_memory.input_height = size.height;
    YoloSegmenter segmenter(in_memory);
    EXPECT_EQ(segmenter.layout().network_size, size);
    EXPECT_EQ(segmenter.layout().num_anchors, ExpectedYoloAnchors(size));
    const auto expected = Segment(python, image);
    const auto got = segmenter.Segment(FrameFromImage(image));
    ASSERT_GE(expected.size(), 2u) << size;  // the player and the ball
    ASSERT_EQ(got.size(), expected.size()) << size;
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].class_id, expected[i].class_id);
      EXPECT_LE(std::abs(got[i].box.x - expected[i].box.x), 1);
      EXPECT_LE(std::abs(got[i].box.y - expected[i].box.y), 1);
      EXPECT_LE(std::abs(got[i].box.width - expected[i].box.width), 1);
      EXPECT_LE(std::abs(got[i].box.height - expected[i].box.height), 1);
    }
  }
}

template <typename E>
void ExpectThrowMentioning(const std::function<void()>& f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << text << "'";
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(YoloResizerTest, BadSizesNameTheKey) {
  ExpectThrowMentioning<ConfigError>(
      [] {
        YoloResizer({330, 256});
      },
      "'width': must be a multiple of 32");
  ExpectThrowMentioning<ConfigError>([] { YoloResizer({320, 0}); }, "'height'");
  DROPD_REQUIRE_MODEL(model_path, kYoloSegModel);
  YoloSegmenter::Options options;
  options.model_path = model_path.string();
  options.input_width = 320;
  options.input_height = 250;
  ExpectThrowMentioning<ConfigError>([&] { YoloSegmenter{options}; },
                                     "'segmentation.input_height': must be a multiple of 32");
}

TEST(YoloResizerTest, OtherModelsAreRefusedWithTheReason) {
  DROPD_REQUIRE_MODEL(fastdepth, kFastDepthModel);
  ExpectThrowMentioning<ModelError>([&] { ResizeTo(ReadModel(fastdepth), 320, 256); },
                                    "is not DropD's NHWC YOLO-seg layout");
  DROPD_REQUIRE_MODEL(selfie, kSelfieModel);  // NHWC [1,256,256,3], but not a YOLO head
  ExpectThrowMentioning<ModelError>([&] { ResizeTo(ReadModel(selfie), 320, 256); },
                                    "expected the YOLOv8-seg head");
  ExpectThrowMentioning<ModelError>([] { ResizeTo("not a model\n", 320, 256); },
                                    "not a valid ONNX file");
}

TEST(YoloResizerTest, TruncatedFilesAreErrorsNeverCrashes) {
  DROPD_REQUIRE_MODEL(model_path, kYoloSegModel);
  const std::string model = ReadModel(model_path);
  ExpectThrowMentioning<ModelError>([&] { ResizeTo(model.substr(0, model.size() / 2), 320, 256); },
                                    "truncated or corrupt");
  const auto dir = ScratchDir();
  ::dropd::testing::WriteTruncatedCopy(model_path, dir / "cut.onnx", 1000);
  ExpectThrowMentioning<ModelError>(
      [&] {
        YoloResizer({320, 256}).ResizeFile((dir / "cut.onnx").string());
      },
      "cut.onnx");
  // Cuts inside the header, throughout the weights and in the last (head) bytes: each either is a
  // ModelError or, cut exactly at a top-level field boundary, still a whole graph.
  std::vector<std::size_t> cuts = {0, 1, 2, 3, 5, 8, 13, 21, 100, 1000};
  for (std::size_t k = 1; k < 40; ++k) cuts.push_back(model.size() * k / 40 + k);
  for (std::size_t back = 1; back < 200; back += 7) cuts.push_back(model.size() - back);
  for (const std::size_t n : cuts) {
    try {
      ResizeTo(model.substr(0, n), 320, 256);
    } catch (const ModelError&) {
    }
  }
}

}  // namespace
}  // namespace dropd::perception
