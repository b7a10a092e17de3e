#pragma once

// One onnx.proto TensorProto (an initializer or a Constant node's value): its name, element type
// and dims, with the element values decoded on demand from the original bytes. Re-encoding keeps
// every field it does not change (name, doc string, external-data entries, ...) verbatim and in
// place, so an unchanged tensor encodes to its original bytes. Only FLOAT and INT64 values are
// decoded: the constants a YOLO input-size rewrite touches are of these two types.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace dropd::perception {

class OnnxTensor {
 public:
  // TensorProto.DataType values DropD decodes.
  static constexpr int kFloat = 1;
  static constexpr int kInt64 = 7;

  // Parses a serialized TensorProto; throws ProtoWireError if it is corrupt. `bytes` must outlive
  // the tensor (values are decoded from it lazily).
  static OnnxTensor Parse(std::string_view bytes);
  static OnnxTensor Parse(std::string&&) = delete;  // a temporary's bytes would dangle

  const std::string& name() const { return name_; }
  int data_type() const { return data_type_; }
  const std::vector<int64_t>& dims() const { return dims_; }
  int64_t NumElements() const;

  // The values (raw_data, or float_data / int64_data). Throw ProtoWireError for another element
  // type, or when the stored values do not match the dims.
  std::vector<float> Floats() const;
  std::vector<int64_t> Int64s() const;

  // This tensor's bytes with new dims and values (of its element type): the value fields are
  // written in the original encoding (raw_data stays raw_data, packed stays packed).
  std::string Encode(const std::vector<int64_t>& dims, const std::vector<float>& values) const;
  std::string Encode(const std::vector<int64_t>& dims, const std::vector<int64_t>& values) const;

 private:
  std::string EncodeWith(const std::vector<int64_t>& dims, int data_field,
                         const std::string& payload) const;

  std::string_view bytes_;
  std::string name_;
  int data_type_ = 0;
  std::vector<int64_t> dims_;
  bool dims_packed_ = false;
  bool has_raw_data_ = false;
};

}  // namespace dropd::perception
