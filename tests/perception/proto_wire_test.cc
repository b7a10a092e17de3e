// The protobuf wire-format reader/writer and the ONNX tensor / model editors built on them, on
// hand-made messages: varint edge cases, nested messages, unknown fields copied verbatim, packed
// and unpacked repeated fields, and corrupt data rejected with ProtoWireError.

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>

#include "dropd/perception/onnx_model_editor.h"
#include "dropd/perception/onnx_tensor.h"
#include "dropd/perception/proto_wire_reader.h"
#include "dropd/perception/proto_wire_writer.h"

namespace dropd::perception {
namespace {

std::string Varint(uint64_t v) {
  std::string out;
  ProtoWireWriter::AppendVarint(v, &out);
  return out;
}

TEST(ProtoWireTest, VarintEdgeCasesRoundTrip) {
  const std::pair<uint64_t, std::size_t> cases[] = {{0, 1},
                                                    {1, 1},
                                                    {127, 1},
                                                    {128, 2},
                                                    {300, 2},
                                                    {16383, 2},
                                                    {16384, 3},
                                                    {uint64_t{1} << 32, 5},
                                                    {uint64_t{1} << 63, 10},
                                                    {std::numeric_limits<uint64_t>::max(), 10}};
  for (const auto& [value, length] : cases) {
    ProtoWireWriter writer;
    writer.Varint(5, value);
    EXPECT_EQ(writer.data().size(), 1 + length) << value;
    ProtoWireReader reader(writer.data());
    ASSERT_TRUE(reader.Next());
    EXPECT_EQ(reader.field(), 5);
    EXPECT_EQ(reader.wire(), WireType::kVarint);
    EXPECT_EQ(reader.Varint(), value);
    EXPECT_FALSE(reader.Next());
  }
  EXPECT_EQ(Varint(300), std::string("\xac\x02"));  // the protobuf documentation's example
  // A negative int64 is a 10-byte varint of its two's complement.
  EXPECT_EQ(Varint(static_cast<uint64_t>(int64_t{-1})).size(), 10u);
}

TEST(ProtoWireTest, MalformedVarintsAreRejected) {
  const std::string too_long = std::string("\x08") + std::string(10, '\xff') + "\x01";
  ProtoWireReader long_reader(too_long);
  ASSERT_TRUE(long_reader.Next());
  EXPECT_THROW(long_reader.Varint(), ProtoWireError);
  // Ten bytes whose last one carries bits above bit 63.
  const std::string overflow = std::string("\x08") + std::string(9, '\xff') + "\x02";
  ProtoWireReader overflow_reader(overflow);
  ASSERT_TRUE(overflow_reader.Next());
  EXPECT_THROW(overflow_reader.Varint(), ProtoWireError);
  ProtoWireReader truncated(std::string("\x08\x80", 2));
  ASSERT_TRUE(truncated.Next());
  EXPECT_THROW(truncated.Varint(), ProtoWireError);
  ProtoWireReader truncated_key(std::string("\x80", 1));
  EXPECT_THROW(truncated_key.Next(), ProtoWireError);
}

TEST(ProtoWireTest, BadKeysAndLengthsAreRejected) {
  EXPECT_THROW(ProtoWireReader(std::string("\x00\x01", 2)).Next(), ProtoWireError);  // field 0
  for (const char wire : {'\x0b', '\x0c', '\x0e', '\x0f'}) {  // wire types 3, 4, 6, 7
    EXPECT_THROW(ProtoWireReader(std::string(1, wire)).Next(), ProtoWireError) << int(wire);
  }
  ProtoWireReader long_bytes(
      std::string("\x0a\x05"
                  "abc"));
  ASSERT_TRUE(long_bytes.Next());
  EXPECT_THROW(long_bytes.Bytes(), ProtoWireError);
  ProtoWireReader short_fixed(std::string("\x0d\x01\x02", 3));
  ASSERT_TRUE(short_fixed.Next());
  EXPECT_THROW(short_fixed.Fixed32(), ProtoWireError);
  ProtoWireReader wrong_type(std::string("\x08\x01", 2));
  ASSERT_TRUE(wrong_type.Next());
  EXPECT_THROW(wrong_type.Bytes(), ProtoWireError);
}

TEST(ProtoWireTest, FixedAndNestedMessages) {
  ProtoWireWriter inner;
  inner.Fixed32(1, 0x01020304u);
  inner.Fixed64(2, 0x0102030405060708ull);
  inner.Bytes(3, "leaf");
  ProtoWireWriter outer;
  outer.Varint(1, 7);
  outer.Bytes(2, inner.data());
  ProtoWireReader reader(outer.data());
  ASSERT_TRUE(reader.Next());
  EXPECT_EQ(reader.Varint(), 7u);
  ASSERT_TRUE(reader.Next());
  ASSERT_EQ(reader.field(), 2);
  ProtoWireReader nested(reader.Bytes());
  ASSERT_TRUE(nested.Next());
  EXPECT_EQ(nested.Fixed32(), 0x01020304u);
  ASSERT_TRUE(nested.Next());
  EXPECT_EQ(nested.Fixed64(), 0x0102030405060708ull);
  ASSERT_TRUE(nested.Next());
  EXPECT_EQ(nested.Bytes(), "leaf");
  EXPECT_FALSE(nested.Next());
  EXPECT_FALSE(reader.Next());
  EXPECT_EQ(inner.data().substr(0, 5), std::string("\x0d\x04\x03\x02\x01"));  // little-endian
}

TEST(ProtoWireTest, UnknownFieldsAreCopiedVerbatim) {
  ProtoWireWriter writer;
  writer.Varint(1000, 42);  // multi-byte key
  writer.Fixed64(3, 9);
  writer.Bytes(536870911, "max field number");
  writer.Fixed32(4, 1);
  // A non-minimal varint (0 in two bytes) is legal and must survive a copy unchanged.
  const std::string message = writer.data() + std::string("\x28\x80\x00", 3);
  ProtoWireWriter copy;
  ProtoWireReader reader(message);
  int fields = 0;
  while (reader.Next()) {
    reader.Skip();
    copy.Raw(reader.FieldBytes());
    ++fields;
  }
  EXPECT_EQ(fields, 5);
  EXPECT_EQ(copy.data(), message);
}

TEST(ProtoWireTest, PackedVarints) {
  const std::string run = Varint(1) + Varint(300) + Varint(8400);
  EXPECT_EQ(ProtoWireReader::PackedVarints(run), (std::vector<uint64_t>{1, 300, 8400}));
  EXPECT_THROW(ProtoWireReader::PackedVarints(std::string("\x01\x80", 2)), ProtoWireError);
}

// A TensorProto: dims (unpacked, as onnx.proto's proto2 `repeated int64 dims` is written),
// data_type, a doc_string an editor must keep, name, and raw_data.
std::string RawTensor(const std::vector<int64_t>& dims, const std::vector<float>& values) {
  ProtoWireWriter t;
  for (int64_t d : dims) t.Varint(1, static_cast<uint64_t>(d));
  t.Varint(2, OnnxTensor::kFloat);
  t.Bytes(8, "anchors");
  t.Bytes(9, std::string(reinterpret_cast<const char*>(values.data()), values.size() * 4));
  t.Bytes(12, "doc string kept");
  return t.Release();
}

TEST(OnnxTensorTest, RawDataDecodesAndReencodesIdentically) {
  const std::vector<float> values = {0.5f, 1.5f, 2.5f, 0.5f, 0.5f, 0.5f};
  const std::string bytes = RawTensor({1, 2, 3}, values);
  const OnnxTensor tensor = OnnxTensor::Parse(bytes);
  EXPECT_EQ(tensor.name(), "anchors");
  EXPECT_EQ(tensor.dims(), (std::vector<int64_t>{1, 2, 3}));
  EXPECT_EQ(tensor.NumElements(), 6);
  EXPECT_EQ(tensor.Floats(), values);
  EXPECT_EQ(tensor.Encode(tensor.dims(), values), bytes);
  const std::vector<float> longer = {1, 2, 3, 4};
  const std::string resized = tensor.Encode({1, 2, 2}, longer);
  EXPECT_EQ(resized, RawTensor({1, 2, 2}, longer));
  EXPECT_THROW(tensor.Int64s(), ProtoWireError);  // a FLOAT tensor
}

TEST(OnnxTensorTest, TypedFieldsPackedAndUnpacked) {
  ProtoWireWriter packed;
  std::string dims = Varint(3);
  packed.Bytes(1, dims);  // packed dims
  packed.Varint(2, OnnxTensor::kInt64);
  packed.Bytes(7, Varint(1) + Varint(32) + Varint(6400));
  packed.Bytes(8, "shape");
  const OnnxTensor shape = OnnxTensor::Parse(packed.data());
  EXPECT_EQ(shape.Int64s(), (std::vector<int64_t>{1, 32, 6400}));
  EXPECT_EQ(shape.Encode({3}, std::vector<int64_t>{1, 32, 6400}), packed.data());
  // Parse() views its bytes, so they must outlive the tensor.
  const std::string changed_bytes = shape.Encode({3}, std::vector<int64_t>{1, 32, 80});
  const OnnxTensor changed = OnnxTensor::Parse(changed_bytes);
  EXPECT_EQ(changed.Int64s(), (std::vector<int64_t>{1, 32, 80}));
  EXPECT_EQ(changed.name(), "shape");

  ProtoWireWriter unpacked;
  unpacked.Varint(1, 2);
  unpacked.Varint(2, OnnxTensor::kFloat);
  unpacked.Fixed32(4, 0x3f800000u);  // 1.0f
  unpacked.Fixed32(4, 0x40000000u);  // 2.0f
  EXPECT_EQ(OnnxTensor::Parse(unpacked.data()).Floats(), (std::vector<float>{1.0f, 2.0f}));
}

TEST(OnnxTensorTest, InconsistentTensorsAreRejected) {
  const std::string short_data = RawTensor({1, 2, 4}, {1, 2, 3});
  EXPECT_THROW(OnnxTensor::Parse(short_data).Floats(), ProtoWireError);
  ProtoWireWriter external;
  external.Bytes(8, "w");
  external.Varint(14, 1);  // data_location EXTERNAL
  EXPECT_THROW(OnnxTensor::Parse(external.data()), ProtoWireError);
}

// A model: ir_version, graph { Constant node, Reshape node, initializer, input with dim_param,
// output }, and an unknown top-level field.
std::string TinyModel() {
  ProtoWireWriter attribute;
  attribute.Bytes(1, "value");
  attribute.Bytes(5, RawTensor({1, 2, 1}, {0.5f, 0.5f}));
  attribute.Varint(20, 4);  // AttributeProto.type = TENSOR
  ProtoWireWriter constant;
  constant.Bytes(2, "grid");
  constant.Bytes(4, "Constant");
  constant.Bytes(5, attribute.data());
  ProtoWireWriter reshape;
  reshape.Bytes(1, "x");
  reshape.Bytes(1, "grid");
  reshape.Bytes(2, "y");
  reshape.Bytes(4, "Reshape");
  ProtoWireWriter dim_param;
  dim_param.Bytes(2, "batch");
  ProtoWireWriter dim_value;
  dim_value.Varint(1, 640);
  ProtoWireWriter shape;
  shape.Bytes(1, dim_param.data());
  shape.Bytes(1, dim_value.data());
  ProtoWireWriter tensor_type;
  tensor_type.Varint(1, 1);
  tensor_type.Bytes(2, shape.data());
  ProtoWireWriter type;
  type.Bytes(1, tensor_type.data());
  ProtoWireWriter input;
  input.Bytes(1, "x");
  input.Bytes(2, type.data());
  ProtoWireWriter output;
  output.Bytes(1, "y");
  output.Bytes(2, type.data());
  ProtoWireWriter graph;
  graph.Bytes(1, constant.data());
  graph.Bytes(1, reshape.data());
  graph.Bytes(5, RawTensor({1, 2, 1}, {8, 8}));
  graph.Bytes(11, input.data());
  graph.Bytes(12, output.data());
  graph.Bytes(13, output.data());  // value_info
  ProtoWireWriter model;
  model.Varint(1, 7);
  model.Bytes(7, graph.data());
  model.Bytes(99, "unknown");
  return model.Release();
}

TEST(OnnxModelEditorTest, UneditedModelSerializesToItsBytes) {
  const std::string model = TinyModel();
  OnnxModelEditor editor(model);
  ASSERT_EQ(editor.nodes().size(), 2u);
  EXPECT_EQ(editor.nodes()[1].op_type, "Reshape");
  EXPECT_EQ(editor.nodes()[1].inputs, (std::vector<std::string>{"x", "grid"}));
  ASSERT_EQ(editor.constants().size(), 2u);
  EXPECT_EQ(editor.constants()[0].name, "grid");  // the Constant node's output
  EXPECT_EQ(editor.constants()[0].node, 0);
  EXPECT_EQ(editor.constants()[1].name, "anchors");  // the initializer
  ASSERT_EQ(editor.inputs().size(), 1u);
  EXPECT_EQ(editor.inputs()[0].shape, (std::vector<int64_t>{-1, 640}));
  EXPECT_EQ(editor.Serialize(), model);
}

TEST(OnnxModelEditorTest, EditsReplaceOnlyTheirMessages) {
  OnnxModelEditor editor(TinyModel());
  const OnnxTensor& grid = editor.constants()[0].tensor;
  editor.ReplaceConstant("grid", grid.Encode({1, 2, 2}, std::vector<float>{1, 2, 3, 4}));
  editor.ReplaceConstant("anchors",
                         editor.constants()[1].tensor.Encode({1}, std::vector<float>{3}));
  editor.SetShape("x", {1, 320});
  editor.DropValueInfo();
  EXPECT_THROW(editor.ReplaceConstant("nothing", ""), std::out_of_range);
  EXPECT_THROW(editor.SetShape("nothing", {1}), std::out_of_range);
  const std::string edited = editor.Serialize();
  OnnxModelEditor reread(edited);
  EXPECT_EQ(reread.constants()[0].tensor.Floats(), (std::vector<float>{1, 2, 3, 4}));
  EXPECT_EQ(reread.constants()[1].tensor.Floats(), (std::vector<float>{3}));
  EXPECT_EQ(reread.inputs()[0].shape, (std::vector<int64_t>{1, 320}));  // dim_param -> value
  EXPECT_EQ(reread.outputs()[0].shape, (std::vector<int64_t>{-1, 640}));
  EXPECT_NE(edited.find("unknown"), std::string::npos);
  EXPECT_EQ(OnnxModelEditor(edited).Serialize(), edited);
}

TEST(OnnxModelEditorTest, CorruptModelsThrow) {
  const std::string model = TinyModel();
  EXPECT_THROW(OnnxModelEditor(std::string("\x08\x07", 2)), ProtoWireError);  // no graph
  for (std::size_t n = 1; n < model.size(); ++n) {
    // Every truncation either throws ProtoWireError or, cut at a field boundary, parses.
    try {
      OnnxModelEditor editor(model.substr(0, n));
      editor.Serialize();
    } catch (const ProtoWireError&) {
    }
  }
}

}  // namespace
}  // namespace dropd::perception
