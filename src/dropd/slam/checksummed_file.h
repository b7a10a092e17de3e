#pragma once

// The container of DropD's binary files (vocabularies, maps):
//   magic (8 bytes) | format version (u32) | payload size (u64) | payload | CRC-32 (u32)
// where the CRC covers every byte before it, header included. Reading checks, in this order, that
// the file exists, the magic, the version, the length (truncation) and the checksum (corruption),
// so each kind of damage gets its own message before any payload byte is interpreted.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace dropd::slam {

inline constexpr std::size_t kMagicSize = 8;
// magic + version + payload size
inline constexpr std::size_t kChecksummedHeaderSize =
    kMagicSize + sizeof(uint32_t) + sizeof(uint64_t);

// Writes atomically (io::AtomicFileWriter): a failure leaves any previous file untouched.
// `magic` must be kMagicSize characters. Throws InputError if the file cannot be written.
void WriteChecksummedFile(const std::filesystem::path& path, std::string_view magic,
                          uint32_t version, const std::string& payload);

// Returns the payload. Throws InputError naming `path` and `what` (e.g. "vocabulary") when the
// file is missing, of another kind or version, truncated, or fails the checksum.
std::string ReadChecksummedFile(const std::filesystem::path& path, std::string_view magic,
                                uint32_t version, const std::string& what);

}  // namespace dropd::slam
