#pragma once

// Typed, key-checked access to a YAML document. Nested maps are flattened into dotted keys
// ("slam.tracking.min_inliers"), so our nested configs and ORB-SLAM3's flat "Camera.fx" keys are read
// the same way. Every read is recorded, which lets the config loader reject unknown (misspelt)
// keys. Wrong types raise ConfigError naming the key, the file and the line.

#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <typeinfo>
#include <vector>

#include "dropd/core/errors.h"

namespace dropd {

class YamlReader {
 public:
  // Throws InputError if the file is missing or is not valid YAML (with the line of the problem).
  static YamlReader FromFile(const std::string& path);
  static YamlReader FromString(const std::string& text, const std::string& source_name);

  bool Has(const std::string& key) const { return entries_.count(key) > 0; }

  // Value of a required key; ConfigError if missing or of the wrong type.
  template <typename T>
  T Get(const std::string& key) const {
    const auto it = entries_.find(key);
    if (it == entries_.end()) throw ConfigError(key, "required key is missing in " + source_);
    return Convert<T>(key, it->second);
  }

  // Overwrites *value if the key is present; leaves the default otherwise.
  template <typename T>
  bool Read(const std::string& key, T* value) const {
    const auto it = entries_.find(key);
    if (it == entries_.end()) return false;
    *value = Convert<T>(key, it->second);
    return true;
  }

  // Flattened keys, sorted.
  std::vector<std::string> Keys() const;
  // Keys present in the document that no Get/Read/MarkUsed touched.
  std::vector<std::string> UnusedKeys() const;
  void MarkUsed(const std::string& key) const { used_.insert(key); }
  const std::string& source() const { return source_; }

 private:
  YamlReader(const YAML::Node& root, std::string source);
  void Flatten(const YAML::Node& node, const std::string& prefix);
  std::string Where(const YAML::Node& node) const;

  template <typename T>
  T Convert(const std::string& key, const YAML::Node& node) const {
    used_.insert(key);
    try {
      if constexpr (std::is_same_v<T, bool>) {
        // yaml-cpp accepts y/n/on/off; be strict so "1" does not silently become true.
        const std::string s = node.as<std::string>();
        if (s == "true" || s == "True" || s == "1") return true;
        if (s == "false" || s == "False" || s == "0") return false;
        throw YAML::BadConversion(node.Mark());
      } else {
        return node.as<T>();
      }
    } catch (const YAML::Exception&) {
      throw ConfigError(key, "expected " + TypeName<T>() + ", got '" + Describe(node) + "' at " +
                                 Where(node));
    }
  }

  template <typename T>
  static std::string TypeName() {
    if constexpr (std::is_same_v<T, bool>) return "a boolean";
    if constexpr (std::is_integral_v<T>) return "an integer";
    if constexpr (std::is_floating_point_v<T>) return "a number";
    if constexpr (std::is_same_v<T, std::string>) return "a string";
    return "a list";
  }
  static std::string Describe(const YAML::Node& node);

  std::string source_;
  std::map<std::string, YAML::Node> entries_;
  mutable std::set<std::string> used_;
};

}  // namespace dropd
