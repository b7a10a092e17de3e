#include "dropd/perception/yolo_model_family.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <optional>
#include <regex>

#include "dropd/core/errors.h"

namespace dropd::perception {
namespace {

constexpr const char* kUnnamed = "YOLO-seg";
constexpr const char* kSegmentTask = "segment";

// "yolo11n-seg", "YOLOv8s-seg", "yolov8n_seg" -> "YOLO11n-seg", "YOLOv8s-seg", "YOLOv8n-seg".
std::optional<std::string> NameIn(const std::string& text) {
  static const std::regex pattern("yolo(v?)([0-9]{1,2})([nslmx]?)", std::regex::icase);
  std::smatch m;
  if (!std::regex_search(text, m, pattern)) return std::nullopt;
  std::string size = m[3].str();
  std::transform(size.begin(), size.end(), size.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return "YOLO" + std::string(m[1].length() ? "v" : "") + m[2].str() + size + "-seg";
}

}  // namespace

YoloModelFamily IdentifyYoloModel(const std::string& model_path,
                                  const std::map<std::string, std::string>& metadata) {
  YoloModelFamily family{kUnnamed, "unknown", ""};
  if (const auto task = metadata.find("task"); task != metadata.end()) family.task = task->second;
  if (const auto d = metadata.find("description"); d != metadata.end()) {
    if (const auto name = NameIn(d->second)) {
      family.name = *name;
      family.source = "metadata";
      return family;
    }
  }
  if (const auto name = NameIn(std::filesystem::path(model_path).filename().string())) {
    family.name = *name;
    family.source = "file name";
  }
  return family;
}

void CheckYoloSegmentationTask(const std::string& model_path, const YoloModelFamily& family) {
  if (family.task.empty() || family.task == kSegmentTask) return;
  throw ModelError(model_path, "is an Ultralytics '" + family.task + "' model (metadata task); " +
                                   "masks need a '-seg' export (task '" + kSegmentTask + "')");
}

}  // namespace dropd::perception
