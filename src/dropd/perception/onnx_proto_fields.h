#pragma once

#include <cstdint>

// Field numbers and enum values of onnx.proto (github.com/onnx/onnx, onnx/onnx.proto) that DropD's
// own protobuf wire reader and writer use to read and edit ONNX models without libprotobuf. One
// list for every reader and editor, so that a field is named, and numbered, once. Each constant is
// `k<Message><Field>` with the message name shortened (TypeProto.Tensor -> TypeTensor); the
// comment after each group names the onnx.proto message.
namespace dropd::perception {

// ModelProto
inline constexpr int kModelIrVersion = 1;
inline constexpr int kModelGraph = 7;
inline constexpr int kModelOpsetImport = 8;
inline constexpr int kModelMetadataProps = 14;

// StringStringEntryProto (ModelProto.metadata_props)
inline constexpr int kEntryKey = 1;
inline constexpr int kEntryValue = 2;

// OperatorSetIdProto
inline constexpr int kOpsetDomain = 1;
inline constexpr int kOpsetVersion = 2;

// GraphProto
inline constexpr int kGraphNode = 1;
inline constexpr int kGraphInitializer = 5;
inline constexpr int kGraphInput = 11;
inline constexpr int kGraphOutput = 12;
inline constexpr int kGraphValueInfo = 13;

// NodeProto
inline constexpr int kNodeInput = 1;
inline constexpr int kNodeOutput = 2;
inline constexpr int kNodeName = 3;
inline constexpr int kNodeOpType = 4;
inline constexpr int kNodeAttribute = 5;

// AttributeProto, and the values of its AttributeType enum (field `type`)
inline constexpr int kAttributeName = 1;
inline constexpr int kAttributeFloat = 2;
inline constexpr int kAttributeString = 4;
inline constexpr int kAttributeTensor = 5;
inline constexpr int kAttributeInts = 8;
inline constexpr int kAttributeType = 20;
inline constexpr int kAttributeTypeFloat = 1;
inline constexpr int kAttributeTypeInts = 7;

// ValueInfoProto
inline constexpr int kValueInfoName = 1;
inline constexpr int kValueInfoType = 2;

// TypeProto (field tensor_type), TypeProto.Tensor (field shape)
inline constexpr int kTypeTensor = 1;
inline constexpr int kTypeTensorShape = 2;

// TensorShapeProto, TensorShapeProto.Dimension
inline constexpr int kShapeDim = 1;
inline constexpr int kDimValue = 1;
inline constexpr int kDimParam = 2;

// TensorProto, and EXTERNAL of its DataLocation enum (field data_location)
inline constexpr int kTensorDims = 1;
inline constexpr int kTensorDataType = 2;
inline constexpr int kTensorFloatData = 4;
inline constexpr int kTensorInt64Data = 7;
inline constexpr int kTensorName = 8;
inline constexpr int kTensorRawData = 9;
inline constexpr int kTensorDataLocation = 14;
inline constexpr uint64_t kTensorLocationExternal = 1;

}  // namespace dropd::perception
