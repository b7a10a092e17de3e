#pragma once

// CRC-32 (the IEEE 802.3 / zlib polynomial, reflected 0xEDB88320) that guards DropD's binary files
// (vocabularies, maps) against truncation and bit rot. Table-driven; the table is built at compile
// time.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace dropd::slam {

// CRC of `size` bytes, continuing from `crc` (0 to start), so large payloads can be fed in pieces.
uint32_t Crc32(const void* data, std::size_t size, uint32_t crc = 0);
inline uint32_t Crc32(std::string_view bytes, uint32_t crc = 0) {
  return Crc32(bytes.data(), bytes.size(), crc);
}

}  // namespace dropd::slam
