#pragma once

// Byte-level helpers for the tests of DropD's checksummed binary files: read, damage, rewrite.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace dropd::testing {

inline std::string ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace dropd::testing
