#include "dropd/perception/onnx_tensor.h"

#include <bit>
#include <cstring>
#include <type_traits>

#include "dropd/perception/onnx_proto_fields.h"
#include "dropd/perception/proto_wire_reader.h"
#include "dropd/perception/proto_wire_writer.h"

namespace dropd::perception {
namespace {

// raw_data is little-endian by the ONNX spec; memcpy is only right on a little-endian host.
static_assert(std::endian::native == std::endian::little, "ONNX raw_data decoding assumes LE");

template <typename T>
std::string ToRaw(const std::vector<T>& values) {
  std::string raw(values.size() * sizeof(T), '\0');
  if (!values.empty()) std::memcpy(raw.data(), values.data(), raw.size());
  return raw;
}

template <typename T>
std::vector<T> FromRaw(std::string_view raw) {
  if (raw.size() % sizeof(T) != 0) {
    throw ProtoWireError("raw_data of " + std::to_string(raw.size()) +
                         " bytes is not a whole number of elements");
  }
  std::vector<T> values(raw.size() / sizeof(T));
  if (!values.empty()) std::memcpy(values.data(), raw.data(), raw.size());
  return values;
}

// Appends one float_data field: packed (a fixed32 run) or one unpacked fixed32.
void AppendFloats(ProtoWireReader* tensor, std::vector<float>* out) {
  if (tensor->wire() == WireType::kFixed32) {
    out->push_back(std::bit_cast<float>(tensor->Fixed32()));
    return;
  }
  const std::vector<float> run = FromRaw<float>(tensor->Bytes());
  out->insert(out->end(), run.begin(), run.end());
}

// Appends one repeated-varint field (dims, int64_data), packed or not.
void AppendVarints(ProtoWireReader* message, std::vector<int64_t>* out) {
  if (message->wire() == WireType::kVarint) {
    out->push_back(static_cast<int64_t>(message->Varint()));
    return;
  }
  for (uint64_t v : ProtoWireReader::PackedVarints(message->Bytes())) {
    out->push_back(static_cast<int64_t>(v));
  }
}

// Decodes the values of `bytes` stored either in raw_data or in the typed field `typed_field`.
template <typename T>
std::vector<T> DecodeValues(std::string_view bytes, int typed_field, int64_t expected,
                            const std::string& name) {
  std::vector<T> values;
  ProtoWireReader tensor(bytes);
  while (tensor.Next()) {
    if (tensor.field() == kTensorRawData) {
      values = FromRaw<T>(tensor.Bytes());
    } else if (tensor.field() == typed_field) {
      if constexpr (std::is_same_v<T, float>) {
        AppendFloats(&tensor, &values);
      } else {
        AppendVarints(&tensor, &values);
      }
    } else {
      tensor.Skip();
    }
  }
  if (static_cast<int64_t>(values.size()) != expected) {
    throw ProtoWireError("tensor '" + name + "' holds " + std::to_string(values.size()) +
                         " values but its dims give " + std::to_string(expected));
  }
  return values;
}

void WriteDims(const std::vector<int64_t>& dims, bool packed, ProtoWireWriter* out) {
  if (!packed) {
    for (int64_t d : dims) out->Varint(kTensorDims, static_cast<uint64_t>(d));
    return;
  }
  std::string run;
  for (int64_t d : dims) ProtoWireWriter::AppendVarint(static_cast<uint64_t>(d), &run);
  out->Bytes(kTensorDims, run);
}

}  // namespace

OnnxTensor OnnxTensor::Parse(std::string_view bytes) {
  OnnxTensor tensor;
  tensor.bytes_ = bytes;
  ProtoWireReader reader(bytes);
  while (reader.Next()) {
    if (reader.field() == kTensorDims) {
      tensor.dims_packed_ = reader.wire() == WireType::kLengthDelimited;
      AppendVarints(&reader, &tensor.dims_);
    } else if (reader.field() == kTensorDataType) {
      tensor.data_type_ = static_cast<int>(reader.Varint());
    } else if (reader.field() == kTensorName) {
      tensor.name_ = std::string(reader.Bytes());
    } else if (reader.field() == kTensorRawData) {
      reader.Bytes();
      tensor.has_raw_data_ = true;
    } else if (reader.field() == kTensorDataLocation &&
               reader.Varint() == kTensorLocationExternal) {
      // Values in a side file: nothing here to decode or rewrite.
      throw ProtoWireError("tensor '" + tensor.name_ + "' keeps its data in an external file");
    } else if (reader.field() != kTensorDataLocation) {
      reader.Skip();
    }
  }
  for (int64_t d : tensor.dims_) {
    if (d < 0) throw ProtoWireError("tensor '" + tensor.name_ + "' has a negative dimension");
  }
  return tensor;
}

int64_t OnnxTensor::NumElements() const {
  int64_t n = 1;
  for (int64_t d : dims_) {
    // Bounded by the file size anyway; stop before the product can overflow.
    if (d > 0 && n > (int64_t{1} << 40) / d) throw ProtoWireError("tensor '" + name_ + "' too big");
    n *= d;
  }
  return n;
}

std::vector<float> OnnxTensor::Floats() const {
  if (data_type_ != kFloat) throw ProtoWireError("tensor '" + name_ + "' is not FLOAT");
  return DecodeValues<float>(bytes_, kTensorFloatData, NumElements(), name_);
}

std::vector<int64_t> OnnxTensor::Int64s() const {
  if (data_type_ != kInt64) throw ProtoWireError("tensor '" + name_ + "' is not INT64");
  return DecodeValues<int64_t>(bytes_, kTensorInt64Data, NumElements(), name_);
}

std::string OnnxTensor::Encode(const std::vector<int64_t>& dims,
                               const std::vector<float>& values) const {
  if (data_type_ != kFloat) throw ProtoWireError("tensor '" + name_ + "' is not FLOAT");
  // float_data is declared packed in onnx.proto: a packed run is the raw little-endian floats.
  return has_raw_data_ ? EncodeWith(dims, kTensorRawData, ToRaw(values))
                       : EncodeWith(dims, kTensorFloatData, ToRaw(values));
}

std::string OnnxTensor::Encode(const std::vector<int64_t>& dims,
                               const std::vector<int64_t>& values) const {
  if (data_type_ != kInt64) throw ProtoWireError("tensor '" + name_ + "' is not INT64");
  if (has_raw_data_) return EncodeWith(dims, kTensorRawData, ToRaw(values));
  std::string run;
  for (int64_t v : values) ProtoWireWriter::AppendVarint(static_cast<uint64_t>(v), &run);
  return EncodeWith(dims, kTensorInt64Data, run);
}

std::string OnnxTensor::EncodeWith(const std::vector<int64_t>& dims, int data_field,
                                   const std::string& payload) const {
  const int typed_field = data_type_ == kFloat ? kTensorFloatData : kTensorInt64Data;
  ProtoWireWriter out;
  bool dims_written = false;
  bool data_written = false;
  ProtoWireReader reader(bytes_);
  while (reader.Next()) {
    reader.Skip();
    const int field = reader.field();
    if (field == kTensorDims) {
      // The new dims go where the first old one was; the rest of the old ones are dropped.
      if (!dims_written) WriteDims(dims, dims_packed_, &out);
      dims_written = true;
    } else if (field == kTensorRawData || field == typed_field) {
      if (!data_written) out.Bytes(data_field, payload);
      data_written = true;
    } else {
      if (!dims_written && field > kTensorDims) WriteDims(dims, dims_packed_, &out);
      dims_written = dims_written || field > kTensorDims;
      out.Raw(reader.FieldBytes());
    }
  }
  if (!dims_written) WriteDims(dims, dims_packed_, &out);
  if (!data_written && !payload.empty()) out.Bytes(data_field, payload);
  return out.Release();
}

}  // namespace dropd::perception
