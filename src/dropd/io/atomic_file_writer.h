#pragma once

// Writes a file so that readers never see it half-written: the data goes to a temporary file in
// the same folder (same file system, so the final rename is atomic) and Commit() renames it over
// the target. If the writer is destroyed without Commit() (an exception, an early return) the
// temporary file is removed and any previous version of the target stays untouched. Every DropD
// writer (trajectories, lists, images, plots) goes through this class.

#include <filesystem>
#include <fstream>
#include <string>

namespace dropd::io {

class AtomicFileWriter {
 public:
  // Opens the temporary file. Throws InputError naming `target` if its folder does not exist or
  // is not writable.
  explicit AtomicFileWriter(std::filesystem::path target, bool binary = false);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  std::ostream& stream() { return out_; }
  void Write(const std::string& text) { out_ << text; }
  void Write(const void* data, std::size_t size);

  // Flushes, closes and renames the temporary file over the target. Throws InputError if any
  // write failed; the target is then left as it was.
  void Commit();

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temporary_path() const { return temporary_; }
  bool committed() const { return committed_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

// Convenience: writes `contents` to `target` atomically.
void WriteFileAtomically(const std::filesystem::path& target, const std::string& contents,
                         bool binary = false);

}  // namespace dropd::io
