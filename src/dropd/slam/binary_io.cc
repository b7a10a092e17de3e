#include <cstring>

#include "dropd/core/errors.h"
#include "dropd/slam/binary_reader.h"
#include "dropd/slam/binary_writer.h"

namespace dropd::slam {

void BinaryWriter::PutString(const std::string& text) {
  Put(static_cast<uint32_t>(text.size()));
  PutBytes(text.data(), text.size());
}

void BinaryWriter::PutVec2(const Vec2d& v) {
  Put(v.x());
  Put(v.y());
}

void BinaryWriter::PutVec3(const Vec3d& v) {
  Put(v.x());
  Put(v.y());
  Put(v.z());
}

BinaryReader::BinaryReader(std::string_view data, std::string source)
    : data_(data), source_(std::move(source)) {}

void BinaryReader::Fail(const std::string& problem) const {
  throw InputError(source_, problem + " (at byte " + std::to_string(offset_) + " of the payload)");
}

void BinaryReader::GetBytes(void* out, std::size_t size) {
  if (size > remaining()) Fail("unexpected end of data");
  std::memcpy(out, data_.data() + offset_, size);
  offset_ += size;
}

std::string BinaryReader::GetString(std::size_t max_length) {
  const auto length = Get<uint32_t>();
  if (length > max_length || length > remaining()) {
    Fail("string of " + std::to_string(length) + " bytes is longer than allowed");
  }
  std::string text(data_.substr(offset_, length));
  offset_ += length;
  return text;
}

Descriptor BinaryReader::GetDescriptor() {
  Descriptor d;
  GetBytes(d.words.data(), sizeof(d.words));
  return d;
}

Vec2d BinaryReader::GetVec2() {
  const double x = Get<double>();
  const double y = Get<double>();
  return {x, y};
}

Vec3d BinaryReader::GetVec3() {
  const double x = Get<double>();
  const double y = Get<double>();
  const double z = Get<double>();
  return {x, y, z};
}

std::size_t BinaryReader::GetCount(std::size_t min_element_bytes, const std::string& what) {
  const auto count = Get<uint64_t>();
  const std::size_t per_element = min_element_bytes == 0 ? 1 : min_element_bytes;
  if (count > remaining() / per_element) {
    Fail("implausible " + what + " count " + std::to_string(count) + " for the " +
         std::to_string(remaining()) + " bytes left");
  }
  return static_cast<std::size_t>(count);
}

}  // namespace dropd::slam
