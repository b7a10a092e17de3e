#pragma once

// Appends protobuf wire-format fields to a byte string: the counterpart of ProtoWireReader for the
// ONNX editors. Fields are written in the order the caller appends them; protobuf writes fields in
// field-number order, so an editor that re-emits a message's fields in their original order (and
// copies the ones it does not change verbatim) reproduces the original bytes.

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

#include "dropd/perception/proto_wire_reader.h"

namespace dropd::perception {

class ProtoWireWriter {
 public:
  void Varint(int field, uint64_t value);
  void Fixed32(int field, uint32_t value);
  void Fixed64(int field, uint64_t value);
  void Bytes(int field, std::string_view bytes);
  // Bytes already in wire format (a field copied from a ProtoWireReader::FieldBytes()).
  void Raw(std::string_view bytes) { out_.append(bytes); }
  // Editors copy ~14 MB models; reserving the expected size avoids regrowing (copies and page
  // faults, most of the rewrite time otherwise).
  void Reserve(std::size_t bytes) { out_.reserve(bytes); }

  const std::string& data() const { return out_; }
  std::string Release() { return std::move(out_); }

  // The varint encoding of `value` (1 to 10 bytes); packed repeated fields are runs of these.
  static void AppendVarint(uint64_t value, std::string* out);

 private:
  void Key(int field, WireType wire);

  std::string out_;
};

}  // namespace dropd::perception
