#include "dropd/app/output_folder.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <fstream>
#include <system_error>

#include "dropd/core/errors.h"

namespace dropd::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kOutKey = "--out";

// Permission bits say nothing for root, and read-only mounts ignore them: only a real write
// proves that the run's results can be stored.
bool CanWriteInto(const fs::path& dir) {
  const fs::path probe = dir / (".dropd_write_test_" + std::to_string(::getpid()));
  bool ok = false;
  {
    std::ofstream out(probe);
    ok = out.good() && (out << "x").good();
  }
  std::error_code ec;
  fs::remove(probe, ec);
  return ok;
}

std::vector<fs::path> EarlierRunFiles(const fs::path& dir) {
  std::vector<fs::path> found;
  std::error_code ec;
  for (const std::string& name : OutputFolder::RunFileNames()) {
    if (fs::exists(dir / name, ec)) found.push_back(dir / name);
  }
  return found;
}

}  // namespace

const std::vector<std::string>& OutputFolder::RunFileNames() {
  static const std::vector<std::string> names = {
      "CameraTrajectory.txt", "KeyFrameTrajectory.txt", "map.ply",
      "frames.csv",           "metrics.json",           "report.html"};
  return names;
}

OutputFolder::OutputFolder(const fs::path& dir, bool overwrite) : dir_(dir) {
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec)) {
    throw ConfigError(kOutKey, "'" + dir_.string() + "' exists and is not a folder");
  }
  if (!fs::exists(dir_, ec)) {
    created_ = fs::create_directories(dir_, ec);
    if (ec || !fs::is_directory(dir_)) {
      throw ConfigError(kOutKey, "cannot create '" + dir_.string() + "': " + ec.message());
    }
  }
  if (!CanWriteInto(dir_)) {
    RemoveIfCreatedAndEmpty();
    throw ConfigError(kOutKey, "cannot write into '" + dir_.string() + "'");
  }
  const std::vector<fs::path> earlier = EarlierRunFiles(dir_);
  if (earlier.empty()) return;
  if (!overwrite) {
    throw ConfigError(kOutKey, "'" + dir_.string() + "' already holds a run (" +
                                   earlier.front().filename().string() +
                                   "); choose another folder or pass --overwrite to replace it");
  }
  for (const fs::path& file : earlier) {
    fs::remove(file, ec);
    if (ec) throw ConfigError(kOutKey, "cannot remove '" + file.string() + "': " + ec.message());
  }
  spdlog::info("--overwrite: removed the earlier run's {} file(s) from {}", earlier.size(),
               dir_.string());
}

void OutputFolder::RemoveIfCreatedAndEmpty() const noexcept {
  if (!created_) return;
  std::error_code ec;
  if (fs::is_empty(dir_, ec) && !ec) fs::remove(dir_, ec);
}

void OutputFolder::CheckWritableFile(const fs::path& file, const std::string& key) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) {
    throw ConfigError(key, "'" + file.string() + "' is a folder, expected a file name");
  }
  const fs::path parent = file.has_parent_path() ? file.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec)) {
    throw ConfigError(key,
                      "folder '" + parent.string() + "' of '" + file.string() + "' does not exist");
  }
  if (!CanWriteInto(parent)) {
    throw ConfigError(key, "cannot write into '" + parent.string() + "'");
  }
}

}  // namespace dropd::app
