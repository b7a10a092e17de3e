#pragma once

// Error-message support for the io layer's YAML readers: finds the line of a (dotted) key in the
// file a YamlReader was loaded from, so value errors that YamlReader cannot see itself (an unknown
// preset, a negative focal length) still name file:line like its type errors do.

#include <string>

#include "dropd/core/errors.h"
#include "dropd/core/yaml_reader.h"

namespace dropd::io {

// "file:line" of `key` (nested or flat dotted spelling) in yaml.source(); just the source name
// when the source is not a readable file or the key is not found.
std::string YamlKeyLocation(const YamlReader& yaml, const std::string& key);

// The problem part of a ConfigError message (without "invalid configuration 'key': ").
std::string ConfigProblem(const ConfigError& error);

// Throws ConfigError(key, problem + " (at file:line)").
[[noreturn]] void ThrowConfigAt(const YamlReader& yaml, const std::string& key,
                                const std::string& problem);

}  // namespace dropd::io
