#pragma once

// Helpers shared by the io, eval and app tests: capture an exception's message so tests can check
// that it names the file, the line and the problem; list a folder to prove nothing was left
// half-written.

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace dropd::testing {

// Runs `f`; returns the what() of the exception of type E it throws, or "<no exception>".
// Another exception type propagates and fails the test.
template <typename E, typename F>
std::string ErrorMessage(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "<no exception>";
}

// Names of all entries of `dir` (including hidden temporary files), sorted.
inline std::vector<std::string> FolderEntries(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace dropd::testing
