#include "dropd/io/yaml_location.h"

#include <fstream>
#include <sstream>

namespace dropd::io {
namespace {

int FindKeyLine(const YAML::Node& node, const std::string& key) {
  if (!node.IsMap()) return 0;
  for (const auto& item : node) {
    if (!item.first.IsScalar()) continue;
    const std::string name = item.first.Scalar();
    if (name == key) return item.first.Mark().line + 1;
    if (key.size() > name.size() && key.compare(0, name.size(), name) == 0 &&
        key[name.size()] == '.') {
      const int line = FindKeyLine(item.second, key.substr(name.size() + 1));
      if (line > 0) return line;
    }
  }
  return 0;
}

}  // namespace

std::string YamlKeyLocation(const YamlReader& yaml, const std::string& key) {
  const std::string& source = yaml.source();
  std::ifstream in(source);
  if (!in) return source;
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  // Same clean-up as YamlReader (OpenCV's "%YAML:1.0" header and matrix tags), keeping lines.
  if (text.rfind("%YAML:", 0) == 0) text.replace(0, text.find('\n'), "");
  for (std::size_t pos; (pos = text.find("!!opencv-matrix")) != std::string::npos;) {
    text.replace(pos, std::string("!!opencv-matrix").size(), "");
  }
  try {
    const int line = FindKeyLine(YAML::Load(text), key);
    if (line > 0) return source + ":" + std::to_string(line);
  } catch (const YAML::Exception&) {
    // The reader already parsed this file; if it changed since, the plain name must do.
  }
  return source;
}

std::string ConfigProblem(const ConfigError& error) {
  const std::string message = error.what();
  const std::string prefix = "invalid configuration '" + error.key() + "': ";
  if (message.rfind(prefix, 0) == 0) return message.substr(prefix.size());
  return message;
}

void ThrowConfigAt(const YamlReader& yaml, const std::string& key, const std::string& problem) {
  throw ConfigError(key, problem + " (at " + YamlKeyLocation(yaml, key) + ")");
}

}  // namespace dropd::io
