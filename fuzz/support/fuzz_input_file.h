#pragma once

// Most DropD parsers take a path, so a fuzz input reaches them through a file. Each process gets
// its own scratch folder under the system temporary folder (parallel fuzzers and the replay tests
// never collide), which is removed when the process exits; the file is rewritten for every input.

#include <filesystem>
#include <string>
#include <string_view>

namespace dropd::fuzz {

class FuzzInputFile {
 public:
  // `name` is the file's name inside the scratch folder, e.g. "groundtruth.txt".
  explicit FuzzInputFile(const std::string& name);

  // Replaces the file's content with `bytes` and returns its path.
  const std::filesystem::path& Write(std::string_view bytes) const;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace dropd::fuzz
