#pragma once

// Reads what BinaryWriter wrote, with bounds checks on every access: running past the end or a
// count that the remaining bytes cannot hold throws InputError naming the file and the byte
// offset, so a damaged file is reported instead of read out of bounds or allocated without limit.

#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>

#include "dropd/core/types.h"
#include "dropd/slam/descriptor.h"

namespace dropd::slam {

class BinaryReader {
 public:
  // `source` names the data in error messages (usually the file path).
  BinaryReader(std::string_view data, std::string source);

  template <typename T>
  T Get() {
    static_assert(std::is_arithmetic_v<T>, "Get reads integers and floating-point values");
    T value;
    GetBytes(&value, sizeof(T));
    return value;
  }
  void GetBytes(void* out, std::size_t size);
  // A string of at most `max_length` bytes.
  std::string GetString(std::size_t max_length);
  Descriptor GetDescriptor();
  Vec2d GetVec2();
  Vec3d GetVec3();
  // A u64 element count, checked against the bytes left: each element takes at least
  // `min_element_bytes`. `what` names the count in the error message.
  std::size_t GetCount(std::size_t min_element_bytes, const std::string& what);

  std::size_t offset() const { return offset_; }
  std::size_t remaining() const { return data_.size() - offset_; }
  const std::string& source() const { return source_; }
  // Throws InputError(source, problem + offset).
  [[noreturn]] void Fail(const std::string& problem) const;

 private:
  std::string_view data_;
  std::string source_;
  std::size_t offset_ = 0;
};

}  // namespace dropd::slam
