#include "dropd/io/atomic_file_writer.h"

#include <unistd.h>

#include <atomic>
#include <system_error>

#include "dropd/core/errors.h"

namespace dropd::io {
namespace {

// Unique per process and writer, so concurrent writers of the same target never share a file.
std::filesystem::path TemporaryPathFor(const std::filesystem::path& target) {
  static std::atomic<unsigned long> counter{0};
  // Built by appending: GCC 12 at -O3 reports a false -Wrestrict for a chain of operator+.
  std::string name = ".";
  name.append(target.filename().string());
  name.append(".tmp.");
  name.append(std::to_string(::getpid()));
  name.append(".");
  name.append(std::to_string(counter++));
  return target.parent_path() / name;
}

}  // namespace

AtomicFileWriter::AtomicFileWriter(std::filesystem::path target, bool binary)
    : target_(std::move(target)) {
  if (target_.filename().empty()) throw InputError(target_.string(), "not a file name");
  const std::filesystem::path folder =
      target_.parent_path().empty() ? std::filesystem::path(".") : target_.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw InputError(target_.string(),
                     "cannot write: folder '" + folder.string() + "' does not exist");
  }
  if (std::filesystem::is_directory(target_, ec)) {
    throw InputError(target_.string(), "cannot write: a folder of that name exists");
  }
  temporary_ = TemporaryPathFor(target_);
  out_.open(temporary_, binary ? std::ios::out | std::ios::binary | std::ios::trunc
                               : std::ios::out | std::ios::trunc);
  if (!out_) {
    throw InputError(target_.string(),
                     "cannot write: folder '" + folder.string() + "' is not writable");
  }
}

AtomicFileWriter::~AtomicFileWriter() {
  if (committed_) return;
  if (out_.is_open()) out_.close();
  std::error_code ec;
  std::filesystem::remove(temporary_, ec);
}

void AtomicFileWriter::Write(const void* data, std::size_t size) {
  out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
}

void AtomicFileWriter::Commit() {
  if (committed_) return;
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail()) {
    throw InputError(target_.string(), "write failed (disk full or I/O error); file not written");
  }
  std::error_code ec;
  std::filesystem::rename(temporary_, target_, ec);
  if (ec) throw InputError(target_.string(), "cannot replace file: " + ec.message());
  committed_ = true;
}

void WriteFileAtomically(const std::filesystem::path& target, const std::string& contents,
                         bool binary) {
  AtomicFileWriter writer(target, binary);
  writer.Write(contents.data(), contents.size());
  writer.Commit();
}

}  // namespace dropd::io
