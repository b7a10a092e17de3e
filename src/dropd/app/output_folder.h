#pragma once

// The output folder of a `dropd run`, checked before any work starts, so a bad --out fails in a
// second rather than after a long run: it must be a folder (or creatable) and writable, and it
// must not hold an earlier run's results unless the caller asked to overwrite them, in which case
// those results are removed first so two runs never mix in one folder. A folder this class
// created is removed again when the run fails before writing anything into it.

#include <filesystem>
#include <string>
#include <vector>

namespace dropd::app {

class OutputFolder {
 public:
  // Creates `dir` if needed. ConfigError("--out") when it is a file, cannot be created or written,
  // or holds an earlier run and `overwrite` is false.
  OutputFolder(const std::filesystem::path& dir, bool overwrite);

  const std::filesystem::path& path() const { return dir_; }

  // For a failed run: removes the folder if this object created it and it is still empty.
  void RemoveIfCreatedAndEmpty() const noexcept;

  // ConfigError(key) unless `file` can be written later: its folder exists and is writable, and it
  // is not itself a folder. Used for --save-map before the run starts.
  static void CheckWritableFile(const std::filesystem::path& file, const std::string& key);

  // The files a run writes (run_outputs.h, report_writer.h): what "an earlier run" means.
  static const std::vector<std::string>& RunFileNames();

 private:
  std::filesystem::path dir_;
  bool created_ = false;
};

}  // namespace dropd::app
