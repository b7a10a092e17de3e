#pragma once

// A cursor over one protobuf message in wire format (varint, fixed32/64, length-delimited). ONNX
// files are protobuf; DropD reads and edits the few onnx.proto fields it needs with this instead of
// depending on libprotobuf. Nested messages are read by constructing a reader over Bytes(). Every
// bound is checked: malformed or truncated data throws ProtoWireError, never reads out of range.

#include <cstdint>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace dropd::perception {

enum class WireType : int { kVarint = 0, kFixed64 = 1, kLengthDelimited = 2, kFixed32 = 5 };

// Malformed protobuf data; callers turn it into a ModelError that names the file.
class ProtoWireError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ProtoWireReader {
 public:
  explicit ProtoWireReader(std::string_view data) : data_(data) {}

  // Reads the next field key; false at the end of the message. Throws for field number 0 or a
  // wire type protobuf does not define (3 and 4, the deprecated groups, included).
  bool Next();
  int field() const { return field_; }
  WireType wire() const { return wire_; }

  // The value of the current field; each throws if the wire type does not match.
  uint64_t Varint();
  uint32_t Fixed32();
  uint64_t Fixed64();
  std::string_view Bytes();
  // Consumes the current field's value, whatever its type.
  void Skip();

  // The whole current field (key and value) as it appears in the data, once its value has been
  // read or skipped: the unit that editors copy verbatim to keep unknown fields byte-for-byte.
  std::string_view FieldBytes() const { return data_.substr(field_start_, pos_ - field_start_); }

  // The values of a packed repeated varint field (a run of varints without keys, e.g. the payload
  // of a packed TensorProto.dims).
  static std::vector<uint64_t> PackedVarints(std::string_view payload);

 private:
  void Expect(WireType wire) const;
  std::string_view Take(std::size_t n, const char* what);
  uint64_t ReadVarint();

  std::string_view data_;
  std::size_t pos_ = 0;
  std::size_t field_start_ = 0;
  int field_ = 0;
  WireType wire_ = WireType::kVarint;
};

}  // namespace dropd::perception
