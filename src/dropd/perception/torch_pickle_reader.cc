#include "dropd/perception/torch_pickle_reader.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "dropd/core/errors.h"
#include "dropd/perception/torch_pickle_reader_machine.h"

namespace dropd::perception {
namespace {

using pickle::ElementSize;
using pickle::Kind;
using pickle::Machine;
using pickle::Malformed;
using pickle::Ref;
using pickle::TensorView;
using pickle::Value;

// torch.save's legacy format starts with this number (a pickled Python int, little-endian bytes)
// followed by the protocol version below.
constexpr unsigned char kMagicNumber[] = {0x6c, 0xfc, 0x9c, 0x46, 0xf9,
                                          0x20, 0x6a, 0xa8, 0x50, 0x19};
constexpr std::int64_t kLegacyProtocolVersion = 1001;
// Guards against absurd sizes in corrupt files; no checkpoint DropD reads comes close.
constexpr std::int64_t kMaxElements = std::int64_t{1} << 31;

float HalfToFloat(std::uint16_t h) {
  const std::uint32_t exponent = (h >> 10) & 0x1fu;
  const std::uint32_t mantissa = h & 0x3ffu;
  float magnitude = 0.0f;
  if (exponent == 0) {
    magnitude = std::ldexp(static_cast<float>(mantissa), -24);
  } else if (exponent == 31) {
    magnitude = mantissa == 0 ? std::numeric_limits<float>::infinity()
                              : std::numeric_limits<float>::quiet_NaN();
  } else {
    magnitude = std::ldexp(static_cast<float>(mantissa | 0x400u), static_cast<int>(exponent) - 25);
  }
  return (h & 0x8000u) ? -magnitude : magnitude;
}

// Element `index` of a little-endian storage as float; the caller checked the bounds.
float ElementAsFloat(std::string_view bytes, std::size_t data_offset, const std::string& dtype,
                     std::int64_t index) {
  const std::size_t size = ElementSize(dtype);
  const std::size_t at = data_offset + static_cast<std::size_t>(index) * size;
  std::uint64_t raw = 0;
  for (std::size_t i = size; i-- > 0;) raw = (raw << 8) | static_cast<unsigned char>(bytes[at + i]);
  if (dtype == "float32" || dtype == "bfloat16") {
    const auto bits = static_cast<std::uint32_t>(dtype == "float32" ? raw : raw << 16);
    float f = 0.0f;
    std::memcpy(&f, &bits, sizeof(f));
    return f;
  }
  if (dtype == "float64") {
    double d = 0.0;
    std::memcpy(&d, &raw, sizeof(d));
    return static_cast<float>(d);
  }
  if (dtype == "float16") return HalfToFloat(static_cast<std::uint16_t>(raw));
  if (dtype == "uint8" || dtype == "bool") return static_cast<float>(raw);
  const int shift = static_cast<int>(64 - 8 * size);  // sign-extend signed integers
  return static_cast<float>(static_cast<std::int64_t>(raw << shift) >> shift);
}

struct StorageRecord {
  std::size_t data_offset = 0;  // byte offset of element 0 in the file
  std::int64_t count = 0;
  std::string dtype;
};

class CheckpointParser {
 public:
  CheckpointParser(std::string_view bytes, std::string source)
      : bytes_(bytes), source_(std::move(source)) {}

  TorchStateDict Parse(const std::string& entry) {
    if (bytes_.substr(0, 4) == std::string_view("PK\x03\x04", 4)) {
      Fail("zip-based torch.save format; re-save it with _use_new_zipfile_serialization=False");
    }
    std::size_t offset = 0;
    const Ref magic = Unpickle(&offset);
    if (magic->kind != Kind::kBigInt ||
        magic->text != std::string(std::begin(kMagicNumber), std::end(kMagicNumber))) {
      Fail("not a legacy torch.save file (magic number missing)");
    }
    const Ref protocol = Unpickle(&offset);
    if (protocol->kind != Kind::kInt || protocol->integer != kLegacyProtocolVersion) {
      Fail("unsupported torch.save protocol version");
    }
    Unpickle(&offset);  // sys info (byte order, type sizes): storages are little-endian
    const Ref root = Unpickle(&offset);
    const Ref keys = Unpickle(&offset);
    ReadStorageRecords(*keys, offset);
    return Materialise(FindStateDict(root, entry));
  }

 private:
  [[noreturn]] void Fail(const std::string& problem) const { throw ModelError(source_, problem); }

  Ref Unpickle(std::size_t* offset) {
    try {
      Machine machine(bytes_, *offset, &arena_);
      Ref value = machine.Run();
      *offset = machine.offset();
      storage_types_.insert(machine.storages().begin(), machine.storages().end());
      return value;
    } catch (const Malformed& e) {
      Fail(std::string("corrupt pickle stream: ") + e.what());
    }
  }

  void ReadStorageRecords(const Value& keys, std::size_t offset) {
    if (keys.kind != Kind::kList) Fail("storage key list missing after the saved object");
    for (const Ref& key : keys.items) {
      if (key->kind != Kind::kString) Fail("storage key is not a string");
      const auto type = storage_types_.find(key->text);
      if (type == storage_types_.end()) Fail("storage '" + key->text + "' is never referenced");
      if (bytes_.size() - offset < sizeof(std::uint64_t)) Fail("file truncated in storage data");
      std::uint64_t count = 0;
      for (std::size_t i = sizeof(count); i-- > 0;) {
        count = (count << 8) | static_cast<unsigned char>(bytes_[offset + i]);
      }
      offset += sizeof(count);
      const std::size_t element_size = ElementSize(type->second);
      if (count > static_cast<std::uint64_t>(kMaxElements) ||
          count > (bytes_.size() - offset) / element_size) {
        Fail("file truncated in storage '" + key->text + "'");
      }
      storages_[key->text] = {offset, static_cast<std::int64_t>(count), type->second};
      offset += static_cast<std::size_t>(count) * element_size;
    }
  }

  Ref FindStateDict(const Ref& root, const std::string& entry) const {
    if (root->kind != Kind::kDict) Fail("the saved object is not a dict");
    for (const auto& [key, value] : root->entries) {
      if (key->kind == Kind::kString && key->text == entry && value->kind == Kind::kDict) {
        return value;
      }
    }
    for (const auto& item : root->entries) {
      if (item.second->kind == Kind::kTensor) return root;  // a bare state dict
    }
    Fail("no '" + entry + "' dict of tensors in the checkpoint");
  }

  TorchStateDict Materialise(const Ref& dict) const {
    TorchStateDict tensors;
    for (const auto& [key, value] : dict->entries) {
      if (key->kind == Kind::kString && value->kind == Kind::kTensor) {
        tensors[key->text] = MaterialiseTensor(key->text, value->tensor);
      }
    }
    if (tensors.empty()) Fail("the state dict holds no tensors");
    return tensors;
  }

  TorchTensor MaterialiseTensor(const std::string& name, const TensorView& view) const {
    const auto record = storages_.find(view.storage_key);
    if (record == storages_.end()) Fail("tensor '" + name + "' refers to a missing storage");
    std::int64_t numel = 1;
    std::int64_t last = view.offset;
    for (std::size_t d = 0; d < view.shape.size(); ++d) {
      const std::int64_t size = view.shape[d];
      const std::int64_t stride = view.stride[d];
      if (size < 0 || (size > 0 && numel > kMaxElements / size) || stride < 0 ||
          stride > kMaxElements) {
        Fail("tensor '" + name + "' has an invalid size or stride");
      }
      numel *= size;
      if (size > 0) last += (size - 1) * stride;
    }
    if (numel > 0 && (view.offset < 0 || last >= record->second.count)) {
      Fail("tensor '" + name + "' reaches beyond its storage");
    }
    TorchTensor out;
    out.dtype = view.dtype;
    out.shape = view.shape;
    out.values.resize(static_cast<std::size_t>(numel));
    std::vector<std::int64_t> index(view.shape.size(), 0);
    for (std::int64_t i = 0; i < numel; ++i) {
      std::int64_t element = view.offset;
      for (std::size_t d = 0; d < index.size(); ++d) element += index[d] * view.stride[d];
      out.values[static_cast<std::size_t>(i)] =
          ElementAsFloat(bytes_, record->second.data_offset, record->second.dtype, element);
      for (std::size_t d = index.size(); d-- > 0;) {  // row-major increment of the index
        if (++index[d] < view.shape[d]) break;
        index[d] = 0;
      }
    }
    return out;
  }

  std::string_view bytes_;
  std::string source_;
  pickle::Arena arena_;  // owns every value of the checkpoint's pickles
  std::map<std::string, std::string> storage_types_;
  std::map<std::string, StorageRecord> storages_;
};

}  // namespace

std::int64_t TorchTensor::numel() const {
  std::int64_t n = 1;
  for (const std::int64_t d : shape) n *= d;
  return n;
}

TorchStateDict TorchPickleReader::ReadStateDict(const std::filesystem::path& file,
                                                const std::string& entry) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ModelError(file.string(), "cannot open the checkpoint file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return ParseStateDict(bytes, file.string(), entry);
}

TorchStateDict TorchPickleReader::ParseStateDict(std::string_view bytes,
                                                 const std::string& source_name,
                                                 const std::string& entry) {
  return CheckpointParser(bytes, source_name).Parse(entry);
}

}  // namespace dropd::perception
