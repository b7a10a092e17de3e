#include "dropd/app/shipped_config.h"

#include <algorithm>

#include "dropd/core/errors.h"

#ifndef DROPD_SOURCE_CONFIGS_DIR
#error "DROPD_SOURCE_CONFIGS_DIR (the configs/ folder) comes from src/dropd/app/CMakeLists.txt"
#endif

namespace dropd::app {

namespace fs = std::filesystem;

std::vector<fs::path> ShippedConfigCandidates(const std::string& name) {
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);  // a deleted current folder just skips candidate 1
  if (!ec) candidates.push_back((cwd / "configs" / name).lexically_normal());
  const fs::path source = (fs::path(DROPD_SOURCE_CONFIGS_DIR) / name).lexically_normal();
  if (std::find(candidates.begin(), candidates.end(), source) == candidates.end()) {
    candidates.push_back(source);
  }
  return candidates;
}

fs::path FindShippedConfig(const std::string& name, const std::string& flag) {
  const std::vector<fs::path> candidates = ShippedConfigCandidates(name);
  std::string tried;
  for (const fs::path& candidate : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return candidate;
    tried += (tried.empty() ? "" : ", ") + candidate.string();
  }
  throw ConfigError(flag, "the default configuration configs/" + name + " was not found (tried " +
                              tried + "); name the file explicitly");
}

}  // namespace dropd::app
