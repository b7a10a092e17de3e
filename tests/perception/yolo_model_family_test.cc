// Naming of YOLO-seg generations from export metadata and file names, and the task check that
// keeps detection-only exports out.

#include <gtest/gtest.h>

#include "dropd/core/errors.h"
#include "dropd/perception/yolo_model_family.h"

namespace dropd::perception {
namespace {

TEST(YoloModelFamilyTest, MetadataDescriptionNamesTheGeneration) {
  const auto f = IdentifyYoloModel(
      "/models/custom.onnx",
      {{"description", "Ultralytics YOLO11n-seg model trained on coco.yaml"}, {"task", "segment"}});
  EXPECT_EQ(f.name, "YOLO11n-seg");
  EXPECT_EQ(f.source, "metadata");
  EXPECT_EQ(f.task, "segment");
  EXPECT_NO_THROW(CheckYoloSegmentationTask("custom.onnx", f));
}

TEST(YoloModelFamilyTest, FileNameNamesItWithoutMetadata) {
  EXPECT_EQ(IdentifyYoloModel("/m/yolov8n-seg/yolov8n-seg.onnx", {}).name, "YOLOv8n-seg");
  EXPECT_EQ(IdentifyYoloModel("yolo11s-seg-320x256.onnx", {}).name, "YOLO11s-seg");
  EXPECT_EQ(IdentifyYoloModel("YOLO11X-SEG.pt", {}).name, "YOLO11x-seg");
  EXPECT_EQ(IdentifyYoloModel("yolo11n-seg.pt", {}).source, "file name");
  // A folder called yolo... does not name the file; nor does a description without a generation.
  const auto unnamed = IdentifyYoloModel("/yolo11/segmenter.onnx", {{"description", "a model"}});
  EXPECT_EQ(unnamed.name, "YOLO-seg");
  EXPECT_EQ(unnamed.source, "unknown");
  // Metadata wins over the file name.
  EXPECT_EQ(
      IdentifyYoloModel("yolov8n-seg.onnx", {{"description", "Ultralytics YOLO11m-seg"}}).name,
      "YOLO11m-seg");
}

TEST(YoloModelFamilyTest, DetectionExportsAreRejected) {
  const auto f = IdentifyYoloModel("yolo11n.onnx", {{"task", "detect"}});
  try {
    CheckYoloSegmentationTask("yolo11n.onnx", f);
    FAIL() << "a detect model was accepted";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("'detect'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("yolo11n.onnx"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dropd::perception
