#pragma once

// Appends fixed-width little-endian values to a byte buffer: the payload of DropD's binary files
// (vocabulary, map). Only the x86-64/ARM64 little-endian layout is supported, which the
// static_assert makes explicit rather than silently writing files other machines misread.

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

#include "dropd/core/types.h"
#include "dropd/slam/descriptor.h"

namespace dropd::slam {

static_assert(std::endian::native == std::endian::little, "binary files assume little endian");

class BinaryWriter {
 public:
  template <typename T>
  void Put(T value) {
    static_assert(std::is_arithmetic_v<T>, "Put takes integers and floating-point values");
    PutBytes(&value, sizeof(T));
  }
  void PutBytes(const void* data, std::size_t size) {
    buffer_.append(static_cast<const char*>(data), size);
  }
  // u32 length, then the bytes.
  void PutString(const std::string& text);
  void PutDescriptor(const Descriptor& d) { PutBytes(d.words.data(), sizeof(d.words)); }
  void PutVec2(const Vec2d& v);
  void PutVec3(const Vec3d& v);

  const std::string& data() const { return buffer_; }
  std::size_t size() const { return buffer_.size(); }

 private:
  std::string buffer_;
};

}  // namespace dropd::slam
