#pragma once

// Which Ultralytics YOLO-seg generation a model file is (YOLOv8-seg, YOLO11-seg, ...). The
// generations share one segmentation head layout (predictions [1,4+classes+32,anchors], prototypes
// [1,32,H/4,W/4]), so the shapes cannot tell them apart and YoloSegmenter runs any of them alike;
// the name is for logs and reports, so a run says which network made its masks. The paper uses
// YOLO11-seg; DropD ships a YOLOv8n-seg conversion.

#include <map>
#include <string>

namespace dropd::perception {

struct YoloModelFamily {
  std::string name;    // e.g. "YOLO11n-seg", "YOLOv8n-seg"; "YOLO-seg" when nothing names it
  std::string source;  // "metadata", "file name" or "unknown"
  std::string task;    // the export's "task" metadata ("segment"), "" when absent
};

// From an Ultralytics export's metadata ("description": "Ultralytics YOLO11n-seg model ...") when
// it names a generation, else from the file name (yolo11n-seg.onnx, yolov8s-seg.pt).
YoloModelFamily IdentifyYoloModel(const std::string& model_path,
                                  const std::map<std::string, std::string>& metadata);

// Throws ModelError naming the file when the metadata says the model is not a segmentation model
// (an Ultralytics "detect" or "pose" export has another head).
void CheckYoloSegmentationTask(const std::string& model_path, const YoloModelFamily& family);

}  // namespace dropd::perception
