#include "dropd/core/resource_paths.h"

#include <cstdlib>

namespace dropd {
namespace {

std::optional<std::filesystem::path> RootFromEnv(const char* variable) {
  const char* value = std::getenv(variable);
  if (value == nullptr || *value == '\0') return std::nullopt;
  std::filesystem::path root(value);
  std::error_code ec;
  if (!std::filesystem::is_directory(root, ec)) return std::nullopt;
  return std::filesystem::absolute(root, ec);
}

std::optional<std::filesystem::path> Resolve(const std::optional<std::filesystem::path>& root,
                                             const std::string& relative) {
  if (!root) return std::nullopt;
  std::filesystem::path path = *root / relative;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  return path;
}

}  // namespace

std::optional<std::filesystem::path> ModelsRoot() { return RootFromEnv("DROPD_MODELS"); }
std::optional<std::filesystem::path> DataRoot() { return RootFromEnv("DROPD_DATA"); }

std::optional<std::filesystem::path> FindModel(const std::string& relative) {
  return Resolve(ModelsRoot(), relative);
}

std::optional<std::filesystem::path> FindData(const std::string& relative) {
  return Resolve(DataRoot(), relative);
}

}  // namespace dropd
