#pragma once

// Streams frames.csv (one row per tracked frame: states, counts, module timings) to disk while the
// run goes, so that its rows never pile up in memory and a crashed or killed run still leaves
// every finished frame on disk. Each row is flushed as it is written.
//
// The timing columns are the modules seen, sorted ("<module>_ms"), as the file has always had; a
// frame that brings a module the header lacks (the first frames were unusable and had none) makes
// the writer rewrite what is on disk once with the wider header, the earlier rows getting 0.000
// there, which is what a writer that knew every module from the start would have written.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dropd/app/frame_log.h"

namespace dropd::app {

class FramesCsvWriter {
 public:
  // Nothing is written before the first Append (a run that fails at once leaves no file).
  explicit FramesCsvWriter(std::filesystem::path path);

  // Writes and flushes one row; InputError naming the file if it cannot be written.
  void Append(const FrameLog& frame);
  // Closes the file; a run without frames gets the header only.
  void Finish();

  const std::filesystem::path& path() const { return path_; }
  std::size_t rows() const { return rows_; }

  // The header line and one row for the given timing columns (sorted module names), with "\n".
  static std::string Header(const std::vector<std::string>& timing_keys);
  static std::string Row(const FrameLog& frame, const std::vector<std::string>& timing_keys);

 private:
  void Widen(const std::vector<std::string>& keys);

  std::filesystem::path path_;
  std::ofstream out_;
  std::vector<std::string> keys_;  // the header's timing columns
  std::size_t rows_ = 0;
  bool started_ = false;  // the header is on disk
};

}  // namespace dropd::app
