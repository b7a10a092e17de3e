#include "dropd/core/yaml_reader.h"

#include <cstdint>

#include "dropd/core/regular_file.h"

namespace dropd {

namespace {

bool IsValidUtf8(const std::string& text) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char lead = bytes[i];
    // Sequence length and the smallest code point it may encode (shorter forms are overlong).
    std::size_t length = 1;
    uint32_t code = lead;
    uint32_t min_code = 0;
    if (lead >= 0xF0 && lead <= 0xF4) {
      length = 4;
      code = lead & 0x07u;
      min_code = 0x10000;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      length = 3;
      code = lead & 0x0Fu;
      min_code = 0x800;
    } else if (lead >= 0xC2 && lead <= 0xDF) {
      length = 2;
      code = lead & 0x1Fu;
      min_code = 0x80;
    } else if (lead >= 0x80) {
      return false;  // a continuation byte, or a lead byte no valid sequence starts with
    }
    if (length > n - i) return false;
    for (std::size_t k = 1; k < length; ++k) {
      if ((bytes[i + k] & 0xC0u) != 0x80u) return false;
      code = (code << 6) | (bytes[i + k] & 0x3Fu);
    }
    // Surrogates and code points past U+10FFFF are not characters.
    if (code < min_code || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return false;
    i += length;
  }
  return true;
}

// YAML text is Unicode, and config strings end up in JSON (metrics.json, reports), whose writer
// throws on bytes that are not UTF-8. yaml-cpp does not check, so every key and scalar value
// (inside lists too) is checked when the file is read, naming the key and line.
void CheckUtf8(const YAML::Node& node, const std::string& key, const std::string& source) {
  if (node.IsScalar() && !IsValidUtf8(node.Scalar())) {
    throw InputError(source, node.Mark().line + 1, "'" + key + "': text is not valid UTF-8");
  }
  if (node.IsSequence()) {
    for (const auto& item : node) CheckUtf8(item, key, source);
  }
  if (node.IsMap()) {
    for (const auto& item : node) {
      CheckUtf8(item.first, key, source);
      CheckUtf8(item.second, key, source);
    }
  }
}

}  // namespace

YamlReader::YamlReader(const YAML::Node& root, std::string source) : source_(std::move(source)) {
  if (root.IsDefined() && !root.IsNull()) {
    if (!root.IsMap()) throw InputError(source_, "top level of a YAML config must be a mapping");
    Flatten(root, "");
  }
}

YamlReader YamlReader::FromFile(const std::string& path) {
  return FromString(ReadRegularFile(path, kMaxConfigFileBytes), path);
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
    // A bad key is reported under its parent: the message itself must stay UTF-8.
    CheckUtf8(item.first, prefix.empty() ? "(top level)" : prefix, source_);
    const std::string name = item.first.as<std::string>();
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    if (item.second.IsMap()) {
      Flatten(item.second, key);
    } else {
      CheckUtf8(item.second, key, source_);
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
