#include "dropd/perception/proto_wire_reader.h"

#include <string>

namespace dropd::perception {
namespace {
constexpr int kMaxVarintBytes = 10;  // 64 bits in 7-bit groups
constexpr int kFieldShift = 3;       // key = field << 3 | wire type
constexpr uint64_t kWireMask = 7;
constexpr uint64_t kMaxFieldNumber = (1u << 29) - 1;  // protobuf's limit
}  // namespace

bool ProtoWireReader::Next() {
  if (pos_ >= data_.size()) return false;
  field_start_ = pos_;
  const uint64_t key = ReadVarint();
  const uint64_t field = key >> kFieldShift;
  const auto wire = static_cast<int>(key & kWireMask);
  if (field == 0) throw ProtoWireError("field number 0 at byte " + std::to_string(field_start_));
  if (field > kMaxFieldNumber) {
    throw ProtoWireError("field number " + std::to_string(field) + " out of range");
  }
  if (wire != 0 && wire != 1 && wire != 2 && wire != 5) {
    throw ProtoWireError("unsupported wire type " + std::to_string(wire) + " of field " +
                         std::to_string(field));
  }
  field_ = static_cast<int>(field);
  wire_ = static_cast<WireType>(wire);
  return true;
}

uint64_t ProtoWireReader::Varint() {
  Expect(WireType::kVarint);
  return ReadVarint();
}

uint32_t ProtoWireReader::Fixed32() {
  Expect(WireType::kFixed32);
  const std::string_view bytes = Take(4, "fixed32");
  uint32_t value = 0;
  for (int i = 3; i >= 0; --i) value = value << 8 | static_cast<uint8_t>(bytes[i]);
  return value;
}

uint64_t ProtoWireReader::Fixed64() {
  Expect(WireType::kFixed64);
  const std::string_view bytes = Take(8, "fixed64");
  uint64_t value = 0;
  for (int i = 7; i >= 0; --i) value = value << 8 | static_cast<uint8_t>(bytes[i]);
  return value;
}

std::string_view ProtoWireReader::Bytes() {
  Expect(WireType::kLengthDelimited);
  const uint64_t size = ReadVarint();
  if (size > data_.size() - pos_) {
    throw ProtoWireError("field " + std::to_string(field_) + " has length " + std::to_string(size) +
                         " but only " + std::to_string(data_.size() - pos_) + " bytes remain");
  }
  return Take(static_cast<std::size_t>(size), "length-delimited field");
}

void ProtoWireReader::Skip() {
  switch (wire_) {
    case WireType::kVarint:
      ReadVarint();
      break;
    case WireType::kFixed64:
      Take(8, "fixed64");
      break;
    case WireType::kLengthDelimited:
      Bytes();
      break;
    case WireType::kFixed32:
      Take(4, "fixed32");
      break;
  }
}

void ProtoWireReader::Expect(WireType wire) const {
  if (wire_ != wire) {
    throw ProtoWireError("field " + std::to_string(field_) + " has wire type " +
                         std::to_string(static_cast<int>(wire_)) + ", expected " +
                         std::to_string(static_cast<int>(wire)));
  }
}

std::string_view ProtoWireReader::Take(std::size_t n, const char* what) {
  if (n > data_.size() - pos_) {
    throw ProtoWireError(std::string(what) + " of field " + std::to_string(field_) +
                         " runs past the end of the data");
  }
  const std::string_view out = data_.substr(pos_, n);
  pos_ += n;
  return out;
}

std::vector<uint64_t> ProtoWireReader::PackedVarints(std::string_view payload) {
  ProtoWireReader run(payload);
  std::vector<uint64_t> values;
  while (run.pos_ < run.data_.size()) values.push_back(run.ReadVarint());
  return values;
}

uint64_t ProtoWireReader::ReadVarint() {
  uint64_t value = 0;
  for (int i = 0; i < kMaxVarintBytes; ++i) {
    if (pos_ >= data_.size()) throw ProtoWireError("varint runs past the end of the data");
    const auto byte = static_cast<uint8_t>(data_[pos_++]);
    // The 10th byte holds only bit 63; anything above it would not fit into 64 bits.
    if (i == kMaxVarintBytes - 1 && byte > 1) throw ProtoWireError("varint overflows 64 bits");
    value |= static_cast<uint64_t>(byte & 0x7f) << (7 * i);
    if ((byte & 0x80) == 0) return value;
  }
  throw ProtoWireError("varint longer than 10 bytes");
}

}  // namespace dropd::perception
