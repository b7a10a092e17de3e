#include "dropd/io/instance_mask_io.h"

#include <limits>
#include <sstream>

#include "dropd/core/errors.h"
#include "dropd/io/atomic_file_writer.h"
#include "dropd/io/depth_image.h"
#include "dropd/io/text_fields.h"

namespace dropd::io {
namespace {
constexpr long long kMaxInstanceId = std::numeric_limits<std::uint16_t>::max();
}

cv::Mat ReadInstanceMaskPng(const std::filesystem::path& path) {
  const cv::Mat raw = ReadImageUnchanged(path);
  if (raw.type() == CV_16UC1) return raw;
  if (raw.type() == CV_8UC1) {
    cv::Mat wide;
    raw.convertTo(wide, CV_16UC1);
    return wide;
  }
  throw InputError(path.string(), "expected a single-channel 8- or 16-bit instance mask, found " +
                                      cv::typeToString(raw.type()));
}

void WriteInstanceMaskPng(const std::filesystem::path& path, const cv::Mat& ids) {
  if (ids.type() != CV_16UC1 && ids.type() != CV_8UC1) {
    throw InputError(path.string(), "instance masks must be CV_16UC1 or CV_8UC1, got " +
                                        cv::typeToString(ids.type()));
  }
  WritePngAtomically(path, ids);
}

std::map<int, InstanceInfo> ReadInstanceTable(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in = OpenTextFile(path);
  std::map<int, InstanceInfo> instances;
  std::map<int, int> lines;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (IsCommentOrBlank(text)) continue;
    const auto fields = SplitFields(text);
    if (fields.size() < 2 || fields.size() > 3) {
      throw InputError(file, line,
                       "expected 'instance_id coco_class_id [name]', found " +
                           std::to_string(fields.size()) + " fields");
    }
    const long long id = ParseInteger(fields[0], file, line, "instance id");
    const long long class_id = ParseInteger(fields[1], file, line, "class id");
    if (id < 1 || id > kMaxInstanceId) {
      throw InputError(file, line,
                       "instance id " + fields[0] + " outside 1.." +
                           std::to_string(kMaxInstanceId) + " (0 is background)");
    }
    if (class_id < 0 || class_id > std::numeric_limits<int>::max()) {
      throw InputError(file, line, "class id " + fields[1] + " must be a non-negative integer");
    }
    const int key = static_cast<int>(id);
    if (instances.count(key) > 0) {
      throw InputError(file, line,
                       "duplicate instance id " + fields[0] + " (also on line " +
                           std::to_string(lines[key]) + ")");
    }
    instances[key] = {static_cast<int>(class_id), fields.size() == 3 ? fields[2] : ""};
    lines[key] = line;
  }
  return instances;
}

void WriteInstanceTable(const std::filesystem::path& path,
                        const std::map<int, InstanceInfo>& instances) {
  std::ostringstream text;
  text << "# instance_id coco_class_id [name]\n";
  for (const auto& [id, info] : instances) {
    if (id < 1 || id > kMaxInstanceId) {
      throw InputError(path.string(), "instance id " + std::to_string(id) + " outside 1.." +
                                          std::to_string(kMaxInstanceId) + "; nothing written");
    }
    if (info.name.find_first_of(" \t\n") != std::string::npos) {
      throw InputError(path.string(),
                       "instance name '" + info.name + "' contains whitespace; nothing written");
    }
    text << id << ' ' << info.class_id;
    if (!info.name.empty()) text << ' ' << info.name;
    text << '\n';
  }
  WriteFileAtomically(path, text.str());
}

std::map<int, int> InstanceClasses(const std::map<int, InstanceInfo>& instances) {
  std::map<int, int> classes;
  for (const auto& [id, info] : instances) classes[id] = info.class_id;
  return classes;
}

}  // namespace dropd::io
