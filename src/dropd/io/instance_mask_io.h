#pragma once

// Ground-truth instance masks of DropD's synthetic sequences: per frame a 16-bit PNG of instance
// ids (0 = background), listed in mask.txt like rgb.txt, and one table instances.txt for the whole
// sequence with lines "instance_id coco_class_id [name]" ('#' comments allowed) that says what
// each instance is (COCO ids: 0 = person).

#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <string>

namespace dropd::io {

struct InstanceInfo {
  int class_id = 0;  // COCO class id
  std::string name;  // optional label, may be empty
};

// Returns CV_16UC1 ids (8-bit masks are widened). InputError if missing, corrupt or multi-channel.
cv::Mat ReadInstanceMaskPng(const std::filesystem::path& path);
// Writes a CV_16UC1 (or CV_8UC1) id mask as PNG, atomically.
void WriteInstanceMaskPng(const std::filesystem::path& path, const cv::Mat& ids);

// InputError naming file and line for a wrong field count, a non-integer, an instance id outside
// 1..65535, a negative class id, or a duplicate instance id.
std::map<int, InstanceInfo> ReadInstanceTable(const std::filesystem::path& path);
void WriteInstanceTable(const std::filesystem::path& path,
                        const std::map<int, InstanceInfo>& instances);

// instance id -> COCO class id, the form InputFrame::instance_classes uses.
std::map<int, int> InstanceClasses(const std::map<int, InstanceInfo>& instances);

}  // namespace dropd::io
