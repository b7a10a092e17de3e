#pragma once

// The error tiers of DropD (see DEVELOPERS.md):
//  * programmer bugs      -> DROPD_ASSERT (core/assert.h), aborts with file:line;
//  * bad input            -> the exceptions below, with a message that names the file, line or key;
//  * expected failures    -> std::optional / status values (e.g. tracking lost), never exceptions.
// The CLI maps every dropd::Error to exit code 2.

#include <stdexcept>
#include <string>

namespace dropd {

// Base of all DropD input errors. Messages are complete sentences meant for the end user.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Malformed or missing input data: files, images, trajectories, models.
// Formats as "<file>:<line>: <problem>" when a line is known, "<file>: <problem>" otherwise.
class InputError : public Error {
 public:
  InputError(const std::string& file, const std::string& problem)
      : Error(file.empty() ? problem : file + ": " + problem), file_(file) {}
  InputError(const std::string& file, int line, const std::string& problem)
      : Error(file + ":" + std::to_string(line) + ": " + problem), file_(file), line_(line) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_ = 0;
};

// An invalid configuration value; the message names the offending key.
class ConfigError : public Error {
 public:
  ConfigError(const std::string& key, const std::string& problem)
      : Error("invalid configuration '" + key + "': " + problem), key_(key) {}

  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// A model file whose inputs/outputs do not match what the wrapper expects, or that fails to load.
class ModelError : public Error {
 public:
  ModelError(const std::string& model, const std::string& problem)
      : Error("model '" + model + "': " + problem) {}
};

}  // namespace dropd
