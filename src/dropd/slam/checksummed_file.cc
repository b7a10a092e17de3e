#include "dropd/slam/checksummed_file.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "dropd/core/assert.h"
#include "dropd/core/errors.h"
#include "dropd/io/atomic_file_writer.h"
#include "dropd/slam/binary_reader.h"
#include "dropd/slam/binary_writer.h"
#include "dropd/slam/crc32.h"

namespace dropd::slam {

void WriteChecksummedFile(const std::filesystem::path& path, std::string_view magic,
                          uint32_t version, const std::string& payload) {
  DROPD_ASSERT(magic.size() == kMagicSize, "file magic must be 8 bytes");
  BinaryWriter header;
  header.PutBytes(magic.data(), magic.size());
  header.Put(version);
  header.Put(static_cast<uint64_t>(payload.size()));
  const uint32_t crc = Crc32(payload, Crc32(header.data()));
  io::AtomicFileWriter writer(path, /*binary=*/true);
  writer.Write(header.data().data(), header.size());
  writer.Write(payload.data(), payload.size());
  writer.Write(&crc, sizeof(crc));
  writer.Commit();
}

namespace {

std::string ReadWholeFile(const std::filesystem::path& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path.string(), what + " file does not exist");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open " + what + " file for reading");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), "read error in " + what + " file");
  return std::move(bytes).str();
}

}  // namespace

std::string ReadChecksummedFile(const std::filesystem::path& path, std::string_view magic,
                                uint32_t version, const std::string& what) {
  DROPD_ASSERT(magic.size() == kMagicSize, "file magic must be 8 bytes");
  const std::string file = ReadWholeFile(path, what);
  const std::string name = path.string();
  if (file.size() < kMagicSize || std::string_view(file).substr(0, kMagicSize) != magic) {
    throw InputError(name,
                     "not a DropD " + what + " file (expected magic '" + std::string(magic) + "')");
  }
  if (file.size() < kChecksummedHeaderSize) {
    throw InputError(name, what + " file is truncated: " + std::to_string(file.size()) +
                               " bytes, shorter than its header");
  }
  BinaryReader header(std::string_view(file).substr(kMagicSize), name);
  const auto file_version = header.Get<uint32_t>();
  if (file_version != version) {
    throw InputError(name, what + " file has format version " + std::to_string(file_version) +
                               ", this build reads version " + std::to_string(version) +
                               "; rebuild the file with this version of dropd");
  }
  const auto payload_size = header.Get<uint64_t>();
  const uint64_t expected = kChecksummedHeaderSize + payload_size + sizeof(uint32_t);
  if (payload_size > file.size() || file.size() != expected) {
    throw InputError(
        name, what + " file is truncated or has trailing bytes: " + std::to_string(file.size()) +
                  " bytes, its header announces " + std::to_string(expected));
  }
  uint32_t stored_crc = 0;
  std::memcpy(&stored_crc, file.data() + file.size() - sizeof(uint32_t), sizeof(uint32_t));
  const uint32_t crc = Crc32(file.data(), file.size() - sizeof(uint32_t));
  if (crc != stored_crc) {
    throw InputError(name, what + " file is corrupted (checksum mismatch)");
  }
  return file.substr(kChecksummedHeaderSize, payload_size);
}

}  // namespace dropd::slam
