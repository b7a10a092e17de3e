#include "dropd/app/timing_series.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <utility>

namespace dropd::app {
namespace {

// Records buffered between writes: 64 KiB, a few hundred frames.
constexpr std::size_t kSpillRecords = 4096;

// An unlinked file in the temporary folder, or -1 (with the reason logged).
int OpenAnonymousFile() {
  std::error_code ec;
  const std::filesystem::path folder = std::filesystem::temp_directory_path(ec);
  if (ec) {
    spdlog::warn("timing statistics stay in memory: no temporary folder ({})", ec.message());
    return -1;
  }
  std::string name = (folder / "dropd_timings_XXXXXX").string();
  const int fd = mkostemp(name.data(), O_CLOEXEC);
  if (fd < 0) {
    spdlog::warn("timing statistics stay in memory: cannot create a file in {} ({})",
                 folder.string(), std::strerror(errno));
    return -1;
  }
  ::unlink(name.c_str());  // gone from the folder now; the data lives until close()
  return fd;
}

bool WriteAll(int fd, const char* data, std::size_t size, off_t offset) {
  while (size > 0) {
    const ssize_t n = ::pwrite(fd, data, size, offset);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
    offset += n;
  }
  return true;
}

}  // namespace

TimingSeries::TimingSeries() : fd_(OpenAnonymousFile()) { pending_.reserve(kSpillRecords); }

TimingSeries::~TimingSeries() {
  if (fd_ >= 0) ::close(fd_);
}

TimingSeries::TimingSeries(TimingSeries&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      writable_(std::exchange(other.writable_, true)),
      spilled_(std::exchange(other.spilled_, 0)),
      records_(std::exchange(other.records_, 0)),
      pending_(std::move(other.pending_)),
      ids_(std::move(other.ids_)) {}

TimingSeries& TimingSeries::operator=(TimingSeries&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    writable_ = std::exchange(other.writable_, true);
    spilled_ = std::exchange(other.spilled_, 0);
    records_ = std::exchange(other.records_, 0);
    pending_ = std::move(other.pending_);
    ids_ = std::move(other.ids_);
  }
  return *this;
}

void TimingSeries::Add(const std::map<std::string, double>& timings_ms) {
  for (const auto& [key, value] : timings_ms) {
    const auto [it, inserted] = ids_.emplace(key, static_cast<std::uint32_t>(ids_.size()));
    pending_.push_back({it->second, 0, value});
  }
  records_ += timings_ms.size();
  if (pending_.size() >= kSpillRecords) Spill();
}

void TimingSeries::Spill() {
  if (fd_ < 0 || !writable_ || pending_.empty()) return;
  const off_t offset = static_cast<off_t>(spilled_ * sizeof(Record));
  if (!WriteAll(fd_, reinterpret_cast<const char*>(pending_.data()),
                pending_.size() * sizeof(Record), offset)) {
    // The file keeps what it has (still read back); from here on the rest stays in memory.
    spdlog::warn("timing statistics: cannot write the temporary file ({}); keeping them in memory",
                 std::strerror(errno));
    writable_ = false;
    return;
  }
  spilled_ += pending_.size();
  pending_.clear();
}

std::vector<std::string> TimingSeries::Keys() const {
  std::vector<std::string> keys;
  for (const auto& [key, id] : ids_) keys.push_back(key);
  return keys;
}

std::vector<double> TimingSeries::Values(const std::string& key) const {
  std::vector<double> values;
  const auto id = ids_.find(key);
  if (id == ids_.end()) return values;
  std::vector<Record> chunk(kSpillRecords);
  for (std::size_t done = 0; fd_ >= 0 && done < spilled_;) {
    const std::size_t want = std::min(chunk.size(), spilled_ - done);
    const ssize_t n = ::pread(fd_, chunk.data(), want * sizeof(Record),
                              static_cast<off_t>(done * sizeof(Record)));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0 || n % sizeof(Record) != 0) {
      spdlog::warn("timing statistics: cannot read the temporary file back; '{}' is partial", key);
      break;
    }
    const std::size_t got = static_cast<std::size_t>(n) / sizeof(Record);
    for (std::size_t i = 0; i < got; ++i) {
      if (chunk[i].key == id->second) values.push_back(chunk[i].value);
    }
    done += got;
  }
  for (const Record& r : pending_) {
    if (r.key == id->second) values.push_back(r.value);
  }
  return values;
}

}  // namespace dropd::app
