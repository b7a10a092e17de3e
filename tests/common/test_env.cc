#include "common/test_env.h"

#include <cstdlib>
#include <fstream>

#include "dropd/core/resource_paths.h"

namespace dropd::testing {

bool InCi() {
  const char* ci = std::getenv("CI");
  if (ci == nullptr) return false;
  const std::string value(ci);
  return value == "true" || value == "1";
}

std::filesystem::path ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "global";
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  const std::filesystem::path dir = std::filesystem::path(DROPD_BINARY_DIR) / "test_scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path;
}

std::optional<std::filesystem::path> ModelPath(const std::string& relative) {
  return FindModel(relative);
}

std::optional<std::filesystem::path> DataPath(const std::string& relative) {
  return FindData(relative);
}

std::string MissingMessage(const char* variable, const std::string& relative) {
  const char* root = std::getenv(variable);
  return "resource '" + relative + "' not found: set " + variable +
         " to the folder that holds it (currently " + (root ? std::string("'") + root + "'" : "unset") +
         "; CI uses ../shared/" + (std::string(variable) == "DROPD_MODELS" ? "models" : "data") + ")";
}

}  // namespace dropd::testing
