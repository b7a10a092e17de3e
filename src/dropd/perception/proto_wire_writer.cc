#include "dropd/perception/proto_wire_writer.h"

namespace dropd::perception {

void ProtoWireWriter::AppendVarint(uint64_t value, std::string* out) {
  while (value >= 0x80) {
    out->push_back(static_cast<char>((value & 0x7f) | 0x80));
    value >>= 7;
  }
  out->push_back(static_cast<char>(value));
}

void ProtoWireWriter::Key(int field, WireType wire) {
  AppendVarint(static_cast<uint64_t>(field) << 3 | static_cast<uint64_t>(wire), &out_);
}

void ProtoWireWriter::Varint(int field, uint64_t value) {
  Key(field, WireType::kVarint);
  AppendVarint(value, &out_);
}

void ProtoWireWriter::Fixed32(int field, uint32_t value) {
  Key(field, WireType::kFixed32);
  for (int i = 0; i < 4; ++i) out_.push_back(static_cast<char>(value >> (8 * i) & 0xff));
}

void ProtoWireWriter::Fixed64(int field, uint64_t value) {
  Key(field, WireType::kFixed64);
  for (int i = 0; i < 8; ++i) out_.push_back(static_cast<char>(value >> (8 * i) & 0xff));
}

void ProtoWireWriter::Bytes(int field, std::string_view bytes) {
  Key(field, WireType::kLengthDelimited);
  AppendVarint(bytes.size(), &out_);
  out_.append(bytes);
}

}  // namespace dropd::perception
