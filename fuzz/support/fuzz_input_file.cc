#include "fuzz/support/fuzz_input_file.h"

#include <unistd.h>

#include <fstream>
#include <stdexcept>

namespace dropd::fuzz {
namespace {

// Owns the per-process scratch folder; its destructor (at exit, which is also how libFuzzer ends a
// run) removes whatever the inputs left behind.
class ScratchFolder {
 public:
  ScratchFolder()
      : path_(std::filesystem::temp_directory_path() /
              ("dropd_fuzz_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

const std::filesystem::path& Folder() {
  static const ScratchFolder folder;
  return folder.path();
}

}  // namespace

FuzzInputFile::FuzzInputFile(const std::string& name) : path_(Folder() / name) {}

const std::filesystem::path& FuzzInputFile::Write(std::string_view bytes) const {
  std::ofstream out(path_, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  // Not bad input but a broken environment (disk full): stop rather than fuzz nothing.
  if (!out) throw std::runtime_error("cannot write fuzz input " + path_.string());
  return path_;
}

}  // namespace dropd::fuzz
