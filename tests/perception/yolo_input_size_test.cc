// Running YOLOv8n-seg below 640x640 for speed. The shared ONNX bakes its input size into decoder
// constants, so OpenCV DNN cannot simply be fed a smaller blob; scripts/resize_yolo_onnx.py writes
// resized copies (here into the test's scratch folder), which must keep finding the same objects.
// The same script's Ultralytics-layout wrapper exercises the NCHW / pixel-box decoding path.

#include <gtest/gtest.h>

#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdlib>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/coco_classes.h"
#include "dropd/perception/non_max_suppression.h"
#include "dropd/perception/yolo_segmenter.h"
#include "perception/perception_test_util.h"

namespace dropd::perception {
namespace {

using ::dropd::testing::FrameFromImage;
using ::dropd::testing::ScratchDir;

const int kPerson = *CocoClassId("person");
const int kSportsBall = *CocoClassId("sports ball");

bool PythonHasOnnx() {
  const std::string python = DROPD_PYTHON;
  return std::system((python + " -c 'import onnx' > /dev/null 2>&1").c_str()) == 0;
}

// Writes a resized / re-laid-out copy with the script; empty path if python3-onnx is missing.
// A failing script (with onnx present) is a test failure.
std::filesystem::path ResizedCopy(const std::filesystem::path& model, const std::string& args,
                                  const std::filesystem::path& output) {
  if (!PythonHasOnnx()) return {};
  const std::string command = std::string(DROPD_PYTHON) + " " + DROPD_SOURCE_DIR +
                              "/scripts/resize_yolo_onnx.py --input '" + model.string() + "' " +
                              args + " --output '" + output.string() + "' > /dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return output;
}

#define DROPD_REQUIRE_COPY(path)                                                                  \
  if (path.empty()) {                                                                             \
    const std::string message =                                                                   \
        std::string("cannot write a resized YOLO copy: ") + DROPD_PYTHON + " needs python3-onnx"; \
    if (::dropd::testing::InCi()) FAIL() << message;                                              \
    GTEST_SKIP() << message;                                                                      \
  }

const Instance* Best(const std::vector<Instance>& instances, int class_id) {
  const Instance* best = nullptr;
  for (const auto& instance : instances) {
    if (instance.class_id == class_id && (!best || instance.score > best->score)) best = &instance;
  }
  return best;
}

std::vector<Instance> SegmentMessi(const std::filesystem::path& model,
                                   const std::filesystem::path& image_path) {
  YoloSegmenter::Options options;
  options.model_path = model.string();
  YoloSegmenter segmenter(options);
  return segmenter.Segment(FrameFromImage(cv::imread(image_path.string())));
}

TEST(YoloInputSizeTest, TheSharedModelCannotRunAtAnotherSizeDirectly) {
  DROPD_REQUIRE_MODEL(model, kYoloSegModel);
  cv::dnn::Net net = cv::dnn::readNetFromONNX(model.string());
  const int sizes[] = {1, 320, 320, 3};
  net.setInput(cv::Mat(4, sizes, CV_32F, cv::Scalar(0.5)));
  // The Reshape constants of the head ([1,32,6400] ...) no longer fit the smaller feature maps.
  EXPECT_THROW(net.forward(), cv::Exception);
}

TEST(YoloInputSizeTest, ResizedCopiesFindThePlayerAndTheBall) {
  DROPD_REQUIRE_MODEL(model, kYoloSegModel);
  DROPD_REQUIRE_SAMPLE(image_path, "messi5.jpg");
  const auto reference = SegmentMessi(model, image_path);
  const Instance* person640 = Best(reference, kPerson);
  ASSERT_NE(person640, nullptr);
  const auto dir = ScratchDir();
  for (const std::string size : {"--size 320", "--size 416", "--width 640 --height 480"}) {
    const auto copy = ResizedCopy(model, size, dir / "resized.onnx");
    DROPD_REQUIRE_COPY(copy);
    YoloSegmenter::Options options;
    options.model_path = copy.string();
    YoloSegmenter segmenter(options);
    EXPECT_EQ(segmenter.layout().num_anchors, ExpectedYoloAnchors(segmenter.layout().network_size));
    const auto instances = segmenter.Segment(FrameFromImage(cv::imread(image_path.string())));
    const Instance* person = Best(instances, kPerson);
    ASSERT_NE(person, nullptr) << size;
    EXPECT_GT(IntersectionOverUnion(cv::Rect2f(person->box), cv::Rect2f(person640->box)), 0.8f)
        << size << ": " << person->box << " vs " << person640->box;
    const Instance* ball = Best(instances, kSportsBall);
    ASSERT_NE(ball, nullptr) << size;
    EXPECT_TRUE(ball->box.contains({362, 312})) << size;
    cv::Mat outside = person->mask.clone();
    outside(person->box).setTo(0);
    EXPECT_EQ(cv::countNonZero(outside), 0) << size;
  }
}

TEST(YoloInputSizeTest, UltralyticsLayoutDecodesLikeTheNhwcModel) {
  DROPD_REQUIRE_MODEL(model, kYoloSegModel);
  DROPD_REQUIRE_SAMPLE(image_path, "messi5.jpg");
  const auto copy = ResizedCopy(model, "--layout ultralytics", ScratchDir() / "ultralytics.onnx");
  DROPD_REQUIRE_COPY(copy);
  YoloSegmenter::Options options;
  options.model_path = copy.string();
  YoloSegmenter segmenter(options);
  EXPECT_FALSE(segmenter.layout().boxes_normalized);
  EXPECT_FALSE(segmenter.layout().protos_nhwc);
  const auto expected = SegmentMessi(model, image_path);
  const auto got = segmenter.Segment(FrameFromImage(cv::imread(image_path.string())));
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].class_id, expected[i].class_id);
    EXPECT_NEAR(got[i].score, expected[i].score, 1e-4);
    EXPECT_LE(std::abs(got[i].box.x - expected[i].box.x), 1);
    EXPECT_LE(std::abs(got[i].box.width - expected[i].box.width), 1);
    const double diff = cv::norm(got[i].mask, expected[i].mask, cv::NORM_L1) / 255.0;
    EXPECT_LT(diff, 0.01 * cv::countNonZero(expected[i].mask) + 10);
  }
}

// A stand-in for a YOLO11-seg export: YOLO11-seg's head has the YOLOv8-seg layout, so the shipped
// YOLOv8n weights in the Ultralytics layout with the metadata an Ultralytics YOLO11 export writes
// are what DropD sees of a YOLO11 file (no YOLO11 weights are available here). It must load, be
// named YOLO11n-seg, and decode exactly as the Ultralytics-layout YOLOv8 copy; the same file
// marked as a detection export is refused.
TEST(YoloInputSizeTest, Yolo11SegExportIsAcceptedAndNamed) {
  DROPD_REQUIRE_MODEL(model, kYoloSegModel);
  DROPD_REQUIRE_SAMPLE(image_path, "messi5.jpg");
  const auto dir = ScratchDir();
  const auto yolo11 =
      ResizedCopy(model,
                  "--layout ultralytics --metadata task=segment --metadata "
                  "'description=Ultralytics YOLO11n-seg model trained on coco.yaml'",
                  dir / "yolo11-standin.onnx");
  DROPD_REQUIRE_COPY(yolo11);
  YoloSegmenter::Options options;
  options.model_path = yolo11.string();
  YoloSegmenter segmenter(options);
  EXPECT_EQ(segmenter.family().name, "YOLO11n-seg");
  EXPECT_EQ(segmenter.family().source, "metadata");
  EXPECT_EQ(segmenter.layout().num_anchors, 8400);
  EXPECT_EQ(segmenter.layout().num_mask_coeffs, 32);
  const auto got = segmenter.Segment(FrameFromImage(cv::imread(image_path.string())));
  const auto expected = SegmentMessi(model, image_path);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].class_id, expected[i].class_id);
    EXPECT_NEAR(got[i].score, expected[i].score, 1e-4);
  }
  YoloSegmenter::Options shipped_options;
  shipped_options.model_path = model.string();
  YoloSegmenter shipped(shipped_options);
  EXPECT_EQ(shipped.family().name, "YOLOv8n-seg");  // from the shipped file's name

  const auto detect =
      ResizedCopy(model, "--layout ultralytics --metadata task=detect", dir / "yolo11-detect.onnx");
  DROPD_REQUIRE_COPY(detect);
  options.model_path = detect.string();
  EXPECT_THROW(YoloSegmenter{options}, ModelError);
}

}  // namespace
}  // namespace dropd::perception
