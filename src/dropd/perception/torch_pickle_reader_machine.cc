#include "dropd/perception/torch_pickle_reader_machine.h"

#include <cstring>

namespace dropd::perception::pickle {
namespace {

// A corrupt length field could otherwise make the stack grow without bound.
constexpr std::size_t kMaxStackDepth = std::size_t{1} << 20;

std::string StorageDtype(const std::string& global) {
  static const std::pair<const char*, const char*> kTypes[] = {
      {"torch.FloatStorage", "float32"}, {"torch.DoubleStorage", "float64"},
      {"torch.HalfStorage", "float16"},  {"torch.BFloat16Storage", "bfloat16"},
      {"torch.LongStorage", "int64"},    {"torch.IntStorage", "int32"},
      {"torch.ShortStorage", "int16"},   {"torch.CharStorage", "int8"},
      {"torch.ByteStorage", "uint8"},    {"torch.BoolStorage", "bool"}};
  for (const auto& [name, dtype] : kTypes) {
    if (global == name) return dtype;
  }
  throw Malformed("unsupported storage type " + global);
}

std::vector<std::int64_t> IntTuple(Ref v, const char* what) {
  if (v->kind != Kind::kTuple) throw Malformed(std::string(what) + " is not a tuple");
  std::vector<std::int64_t> out;
  for (const Ref item : v->items) {
    if (item->kind != Kind::kInt) throw Malformed(std::string(what) + " holds a non-integer");
    out.push_back(item->integer);
  }
  return out;
}

}  // namespace

std::size_t ElementSize(const std::string& dtype) {
  if (dtype == "float64" || dtype == "int64") return 8;
  if (dtype == "float32" || dtype == "int32") return 4;
  if (dtype == "float16" || dtype == "bfloat16" || dtype == "int16") return 2;
  return 1;  // int8, uint8, bool
}

Ref Machine::Run() {
  while (true) {
    const auto op = static_cast<unsigned char>(Bytes(1)[0]);
    if (op == '.') {  // STOP
      if (stack_.size() != 1 || !marks_.empty()) throw Malformed("unbalanced stack at STOP");
      return stack_.back();
    }
    if (!StepScalar(op) && !StepStack(op) && !StepContainer(op) && !StepObject(op)) {
      throw Malformed("unsupported pickle opcode " + std::to_string(op));
    }
    if (stack_.size() > kMaxStackDepth || marks_.size() > kMaxStackDepth) {
      throw Malformed("stack too deep");
    }
  }
}

std::string_view Machine::Bytes(std::size_t n) {
  if (n > bytes_.size() - pos_) throw Malformed("unexpected end of data");
  const std::string_view out = bytes_.substr(pos_, n);
  pos_ += n;
  return out;
}

std::uint64_t Machine::UintLe(std::size_t n) {
  const std::string_view b = Bytes(n);
  std::uint64_t v = 0;
  for (std::size_t i = n; i-- > 0;) v = (v << 8) | static_cast<unsigned char>(b[i]);
  return v;
}

std::string Machine::Line() {
  const std::size_t end = bytes_.find('\n', pos_);
  if (end == std::string_view::npos) throw Malformed("unterminated GLOBAL");
  std::string out(bytes_.substr(pos_, end - pos_));
  pos_ = end + 1;
  return out;
}

Ref Machine::Pop() {
  if (stack_.empty() || (!marks_.empty() && stack_.size() <= marks_.back())) {
    throw Malformed("stack underflow");
  }
  Ref v = stack_.back();
  stack_.pop_back();
  return v;
}

Ref& Machine::Top() {
  if (stack_.empty()) throw Malformed("stack underflow");
  return stack_.back();
}

std::vector<Ref> Machine::PopToMark() {
  if (marks_.empty()) throw Malformed("missing MARK");
  const std::size_t mark = marks_.back();
  marks_.pop_back();
  std::vector<Ref> items(stack_.begin() + static_cast<std::ptrdiff_t>(mark), stack_.end());
  stack_.resize(mark);
  return items;
}

void Machine::PushInt(std::int64_t i) {
  Ref v = Make(Kind::kInt);
  v->integer = i;
  Push(std::move(v));
}

void Machine::PushString(std::size_t length) {
  Ref v = Make(Kind::kString);
  v->text = std::string(Bytes(length));
  Push(std::move(v));
}

void Machine::PushTuple(std::vector<Ref> items) {
  Ref v = Make(Kind::kTuple);
  v->items = std::move(items);
  Push(std::move(v));
}

// LONG1/LONG4: little-endian two's complement. Values wider than 64 bits (torch's magic number)
// keep their raw bytes.
void Machine::PushLong(std::size_t length) {
  const std::string_view b = Bytes(length);
  if (length > sizeof(std::uint64_t)) {
    Ref v = Make(Kind::kBigInt);
    v->text = std::string(b);
    Push(std::move(v));
    return;
  }
  std::uint64_t v = 0;
  for (std::size_t i = length; i-- > 0;) v = (v << 8) | static_cast<unsigned char>(b[i]);
  if (length > 0 && length < sizeof(v) && (static_cast<unsigned char>(b[length - 1]) & 0x80u)) {
    v |= ~std::uint64_t{0} << (8 * length);
  }
  PushInt(static_cast<std::int64_t>(v));
}

void Machine::PushFloat() {  // BINFLOAT is big-endian
  const std::string_view b = Bytes(sizeof(double));
  std::uint64_t bits = 0;
  for (const char c : b) bits = (bits << 8) | static_cast<unsigned char>(c);
  Ref v = Make(Kind::kFloat);
  std::memcpy(&v->real, &bits, sizeof(double));
  Push(std::move(v));
}

void Machine::Memo(std::uint64_t index) { memo_[index] = Top(); }

void Machine::Recall(std::uint64_t index) {
  const auto it = memo_.find(index);
  if (it == memo_.end()) throw Malformed("memo entry missing");
  Push(it->second);
}

void Machine::SetItems(std::vector<Ref> flat) {
  Ref dict = Pop();
  if (dict->kind != Kind::kDict && dict->kind != Kind::kOpaque) {
    throw Malformed("SETITEMS on a non-dict");
  }
  if (flat.size() % 2 != 0) throw Malformed("odd number of dict items");
  for (std::size_t i = 0; i < flat.size(); i += 2) dict->entries.emplace_back(flat[i], flat[i + 1]);
  Push(std::move(dict));
}

void Machine::Appends(std::vector<Ref> items) {
  Ref list = Pop();
  if (list->kind != Kind::kList && list->kind != Kind::kOpaque) {
    throw Malformed("APPEND on a non-list");
  }
  list->items.insert(list->items.end(), items.begin(), items.end());
  Push(std::move(list));
}

bool Machine::StepScalar(unsigned char op) {
  switch (op) {
    case 0x80:
      Bytes(1);
      return true;  // PROTO
    case 0x95:
      Bytes(8);
      return true;  // FRAME
    case 'N':
      Push(Make(Kind::kNone));
      return true;
    case 0x88:    // NEWTRUE
    case 0x89: {  // NEWFALSE
      Ref v = Make(Kind::kBool);
      v->integer = op == 0x88 ? 1 : 0;
      Push(std::move(v));
      return true;
    }
    case 'J':
      PushInt(static_cast<std::int32_t>(UintLe(4)));
      return true;  // BININT
    case 'K':
      PushInt(static_cast<std::int64_t>(UintLe(1)));
      return true;  // BININT1
    case 'M':
      PushInt(static_cast<std::int64_t>(UintLe(2)));
      return true;  // BININT2
    case 0x8a:
      PushLong(UintLe(1));
      return true;  // LONG1
    case 0x8b:
      PushLong(UintLe(4));
      return true;  // LONG4
    case 'G':
      PushFloat();
      return true;  // BINFLOAT
    case 'X':
    case 'T':
    case 'B':
      PushString(UintLe(4));
      return true;  // BINUNICODE/STRING/BYTES
    case 0x8c:
    case 'U':
    case 'C':
      PushString(UintLe(1));
      return true;  // SHORT_ variants
    case 0x8d:
    case 0x8e:
      PushString(UintLe(8));
      return true;  // BINUNICODE8, BINBYTES8
    default:
      return false;
  }
}

bool Machine::StepStack(unsigned char op) {
  switch (op) {
    case '(':  // MARK
      marks_.push_back(stack_.size());
      return true;
    case '0':  // POP
      Pop();
      return true;
    case '1':  // POP_MARK
      PopToMark();
      return true;
    case '2':  // DUP
      Push(Top());
      return true;
    case 'q':  // BINPUT
      Memo(UintLe(1));
      return true;
    case 'r':  // LONG_BINPUT
      Memo(UintLe(4));
      return true;
    case 0x94:  // MEMOIZE
      Memo(memo_.size());
      return true;
    case 'h':  // BINGET
      Recall(UintLe(1));
      return true;
    case 'j':  // LONG_BINGET
      Recall(UintLe(4));
      return true;
    default:
      return false;
  }
}

bool Machine::StepContainer(unsigned char op) {
  switch (op) {
    case ')':  // EMPTY_TUPLE
      PushTuple({});
      return true;
    case 't':  // TUPLE
      PushTuple(PopToMark());
      return true;
    case 0x85:    // TUPLE1
    case 0x86:    // TUPLE2
    case 0x87: {  // TUPLE3
      std::vector<Ref> items(static_cast<std::size_t>(op - 0x84));
      for (std::size_t i = items.size(); i-- > 0;) items[i] = Pop();
      PushTuple(std::move(items));
      return true;
    }
    case ']':  // EMPTY_LIST
      Push(Make(Kind::kList));
      return true;
    case 'l': {  // LIST
      Ref v = Make(Kind::kList);
      v->items = PopToMark();
      Push(std::move(v));
      return true;
    }
    case 'a':  // APPEND
      Appends({Pop()});
      return true;
    case 'e':  // APPENDS
      Appends(PopToMark());
      return true;
    case '}':  // EMPTY_DICT
      Push(Make(Kind::kDict));
      return true;
    case 'd': {  // DICT
      std::vector<Ref> flat = PopToMark();
      Push(Make(Kind::kDict));
      SetItems(std::move(flat));
      return true;
    }
    case 's': {  // SETITEM
      Ref value = Pop();
      Ref key = Pop();
      SetItems({key, value});
      return true;
    }
    case 'u':  // SETITEMS
      SetItems(PopToMark());
      return true;
    default:
      return false;
  }
}

bool Machine::StepObject(unsigned char op) {
  switch (op) {
    case 'c': {  // GLOBAL
      Ref v = Make(Kind::kGlobal);
      const std::string module = Line();
      v->text = module + "." + Line();
      Push(std::move(v));
      return true;
    }
    case 0x93: {  // STACK_GLOBAL
      const Ref name = Pop();
      const Ref module = Pop();
      if (name->kind != Kind::kString || module->kind != Kind::kString) {
        throw Malformed("bad STACK_GLOBAL");
      }
      Ref v = Make(Kind::kGlobal);
      v->text = module->text + "." + name->text;
      Push(std::move(v));
      return true;
    }
    case 'R':
      Reduce();
      return true;
    case 0x81:
      Pop();
      Pop();
      Push(Make(Kind::kOpaque));
      return true;  // NEWOBJ
    case 'b':
      Pop();
      Top();
      return true;  // BUILD: object state (state_dict._metadata) unused
    case 'Q':
      PersistentLoad();
      return true;  // BINPERSID
    default:
      return false;
  }
}

// torch.save's persistent id of a storage: ('storage', StorageType, key, location, numel, view).
void Machine::PersistentLoad() {
  const Ref pid = Pop();
  if (pid->kind != Kind::kTuple || pid->items.size() < 5 || pid->items[0]->kind != Kind::kString ||
      pid->items[0]->text != "storage" || pid->items[1]->kind != Kind::kGlobal ||
      pid->items[2]->kind != Kind::kString || pid->items[4]->kind != Kind::kInt) {
    throw Malformed("unsupported persistent id");
  }
  Ref storage = Make(Kind::kStorage);
  storage->text = pid->items[2]->text;
  storage->tensor.dtype = StorageDtype(pid->items[1]->text);
  storage->integer = pid->items[4]->integer;
  const auto [it, inserted] = storages_.emplace(storage->text, storage->tensor.dtype);
  if (!inserted && it->second != storage->tensor.dtype) throw Malformed("storage with two types");
  Push(std::move(storage));
}

void Machine::Reduce() {
  const Ref args = Pop();
  const Ref callable = Pop();
  if (args->kind != Kind::kTuple) throw Malformed("REDUCE arguments are not a tuple");
  const std::string name = callable->kind == Kind::kGlobal ? callable->text : "";
  if (name == "collections.OrderedDict") {
    Push(Make(Kind::kDict));
  } else if (name == "torch._utils._rebuild_tensor_v2" || name == "torch._utils._rebuild_tensor") {
    if (args->items.size() < 4 || args->items[0]->kind != Kind::kStorage ||
        args->items[1]->kind != Kind::kInt) {
      throw Malformed("bad tensor arguments");
    }
    Ref tensor = Make(Kind::kTensor);
    tensor->tensor.storage_key = args->items[0]->text;
    tensor->tensor.dtype = args->items[0]->tensor.dtype;
    tensor->tensor.offset = args->items[1]->integer;
    tensor->tensor.shape = IntTuple(args->items[2], "tensor size");
    tensor->tensor.stride = IntTuple(args->items[3], "tensor stride");
    if (tensor->tensor.shape.size() != tensor->tensor.stride.size()) {
      throw Malformed("tensor size and stride differ in length");
    }
    Push(std::move(tensor));
  } else if (name == "torch._utils._rebuild_parameter" && !args->items.empty()) {
    Push(args->items[0]);  // a Parameter is its data tensor
  } else {
    Push(Make(Kind::kOpaque));
  }
}

}  // namespace dropd::perception::pickle
