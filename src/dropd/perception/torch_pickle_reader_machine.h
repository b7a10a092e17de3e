#pragma once

// Internal to TorchPickleReader: the pickle interpreter. It executes the protocol-2 opcodes that
// torch.save emits (plus protocol-4 framing) and rebuilds the part of the Python object graph the
// reader needs: dicts, lists, tuples, scalars, strings, and the two torch-specific objects, storage
// persistent ids and tensors rebuilt from them. Unknown callables (optimizer classes ...) become
// opaque objects, so whole checkpoints parse without being understood. Every byte read and every
// stack/memo access is checked; any violation throws pickle::Malformed.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace dropd::perception::pickle {

struct Malformed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class Kind {
  kNone,
  kBool,
  kInt,
  kBigInt,
  kFloat,
  kString,
  kTuple,
  kList,
  kDict,
  kGlobal,
  kStorage,
  kTensor,
  kOpaque
};

// Where a tensor's elements live: storage key and type, element offset, sizes and strides.
struct TensorView {
  std::string storage_key;
  std::string dtype;
  std::int64_t offset = 0;
  std::vector<std::int64_t> shape;
  std::vector<std::int64_t> stride;
};

struct Value;
// Values live in an Arena and are referred to by pointer, so that a memoised object mutated later
// (SETITEMS after BINPUT) is seen through every reference, as in Python, and so that the cycles a
// corrupt stream can build (a list appended to itself) cannot leak memory.
using Ref = Value*;

struct Value {
  Kind kind = Kind::kNone;
  std::int64_t integer = 0;  // int, bool, storage element count
  double real = 0.0;
  std::string text;  // string, global "module.name", storage key, raw big-int bytes
  std::vector<Ref> items;
  std::vector<std::pair<Ref, Ref>> entries;
  TensorView tensor;  // kTensor; kStorage uses tensor.dtype
};

// Owns every Value of one checkpoint; they all go when it goes.
class Arena {
 public:
  Ref Make(Kind kind) {
    values_.emplace_back();
    values_.back().kind = kind;
    return &values_.back();
  }

 private:
  std::deque<Value> values_;  // stable addresses
};

// Bytes per element of a storage dtype ("float32" -> 4).
std::size_t ElementSize(const std::string& dtype);

class Machine {
 public:
  // Values are created in *arena, which must outlive every Ref the machine returns.
  Machine(std::string_view bytes, std::size_t offset, Arena* arena)
      : bytes_(bytes), pos_(offset), arena_(arena) {}

  // Runs to the next STOP and returns the single object left on the stack.
  Ref Run();
  // Byte offset just after the STOP.
  std::size_t offset() const { return pos_; }
  // Storage key -> dtype of every storage persistent id seen.
  const std::map<std::string, std::string>& storages() const { return storages_; }

 private:
  std::string_view Bytes(std::size_t n);
  std::uint64_t UintLe(std::size_t n);
  std::string Line();
  Ref Pop();
  Ref& Top();
  std::vector<Ref> PopToMark();
  void Push(Ref v) { stack_.push_back(std::move(v)); }
  void PushInt(std::int64_t i);
  void PushString(std::size_t length);
  void PushTuple(std::vector<Ref> items);
  void PushLong(std::size_t length);
  void PushFloat();
  void Memo(std::uint64_t index);
  void Recall(std::uint64_t index);
  void SetItems(std::vector<Ref> flat);
  void Appends(std::vector<Ref> items);

  bool StepScalar(unsigned char op);
  bool StepStack(unsigned char op);
  bool StepContainer(unsigned char op);
  bool StepObject(unsigned char op);
  void PersistentLoad();
  void Reduce();

  Ref Make(Kind kind) { return arena_->Make(kind); }

  std::string_view bytes_;
  std::size_t pos_;
  Arena* arena_;
  std::vector<Ref> stack_;
  std::vector<std::size_t> marks_;
  std::unordered_map<std::uint64_t, Ref> memo_;
  std::map<std::string, std::string> storages_;
};

}  // namespace dropd::perception::pickle
