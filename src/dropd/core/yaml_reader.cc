#include "dropd/core/yaml_reader.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace dropd {

YamlReader::YamlReader(const YAML::Node& root, std::string source) : source_(std::move(source)) {
  if (root.IsDefined() && !root.IsNull()) {
    if (!root.IsMap()) throw InputError(source_, "top level of a YAML config must be a mapping");
    Flatten(root, "");
  }
}

YamlReader YamlReader::FromFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw InputError(path, std::filesystem::exists(path) ? "cannot read file" : "file not found");
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  return FromString(buffer.str(), path);
}

YamlReader YamlReader::FromString(const std::string& text, const std::string& source_name) {
  // OpenCV FileStorage files (ORB-SLAM3 settings) start with "%YAML:1.0", which is not a valid YAML
  // directive; blank it (keeping line numbers) and drop OpenCV's "!!opencv-matrix" tags.
  std::string cleaned = text;
  if (cleaned.rfind("%YAML:", 0) == 0) {
    const auto eol = cleaned.find('\n');
    cleaned.replace(0, eol == std::string::npos ? cleaned.size() : eol, "");
  }
  for (std::size_t pos; (pos = cleaned.find("!!opencv-matrix")) != std::string::npos;) {
    cleaned.replace(pos, std::string("!!opencv-matrix").size(), "");
  }
  try {
    return YamlReader(YAML::Load(cleaned), source_name);
  } catch (const YAML::Exception& e) {
    throw InputError(source_name, e.mark.line + 1, "invalid YAML: " + e.msg);
  }
}

void YamlReader::Flatten(const YAML::Node& node, const std::string& prefix) {
  for (const auto& item : node) {
    const std::string name = item.first.as<std::string>();
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    if (item.second.IsMap()) {
      Flatten(item.second, key);
    } else {
      if (entries_.count(key) > 0) {
        throw InputError(source_, item.first.Mark().line + 1, "duplicate key '" + key + "'");
      }
      entries_[key] = item.second;
    }
  }
}

std::vector<std::string> YamlReader::Keys() const {
  std::vector<std::string> keys;
  for (const auto& entry : entries_) keys.push_back(entry.first);
  return keys;
}

std::vector<std::string> YamlReader::UnusedKeys() const {
  std::vector<std::string> unused;
  for (const auto& entry : entries_) {
    if (used_.count(entry.first) == 0) unused.push_back(entry.first);
  }
  return unused;
}

std::string YamlReader::Where(const YAML::Node& node) const {
  const auto mark = node.Mark();
  if (mark.line < 0) return source_;
  return source_ + ":" + std::to_string(mark.line + 1);
}

std::string YamlReader::Describe(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) return "<list>";
  if (node.IsNull()) return "<empty>";
  return "<mapping>";
}

}  // namespace dropd
