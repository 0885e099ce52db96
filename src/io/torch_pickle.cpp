// The restricted pickle reader: a stack machine over the opcodes torch.save's pickles use.
#include "vqgrasp/io/torch_pickle.hpp"

#include <cstring>
#include <map>
#include <unordered_map>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::io {

PickleRef PickleValue::find(std::string_view key) const {
  if (kind != Kind::kDict) return nullptr;
  for (std::size_t i = 0; i + 1 < items.size(); i += 2)
    if (items[i]->kind == Kind::kString && items[i]->text == key) return items[i + 1];
  return nullptr;
}

namespace {
using Kind = PickleValue::Kind;

// Deeper trees are refused: torch's are a few levels deep, and a value's destructor recurses.
constexpr int kMaxDepth = 1000;

class Reader {
 public:
  Reader(std::string_view data, std::size_t position, const std::string& source,
         const PersistentLoad& persistent_load)
      : data_(data), at_(position), source_(source), persistent_load_(persistent_load) {}
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  // A stream that failed may have left a value containing itself: every link is cut, so that
  // all values are freed.
  ~Reader() {
    if (acyclic_) return;
    for (const PickleRef& v : made_) v->items.clear(), v->state.reset(), v->storage.reset();
  }

  PickleRef run() {
    while (true) {
      const std::size_t where = at_;
      const auto op = static_cast<unsigned char>(take(1)[0]);
      if (op == '.') {  // STOP
        if (stack_.size() != 1 || !marks_.empty())
          fail(where, "STOP with " + std::to_string(stack_.size()) + " values on the stack");
        check_acyclic_and_shallow(where);
        return stack_.back();
      }
      step(op, where);
    }
  }
  std::size_t position() const { return at_; }

 private:
  PickleRef make(Kind kind) {
    auto v = std::make_shared<PickleValue>();
    v->kind = kind;
    made_.push_back(v);
    return v;
  }

  // Every value made (a list or dict may have been given itself, APPEND after a memo GET) is
  // walked without recursion; a cycle or a tree deeper than kMaxDepth is refused.
  void check_acyclic_and_shallow(std::size_t where) {
    constexpr int kOnPath = -1;
    std::unordered_map<const PickleValue*, int> depth;  // of the finished ones; kOnPath meanwhile
    const auto children = [](const PickleValue& v) {
      std::vector<const PickleValue*> out;
      for (const PickleRef& i : v.items) out.push_back(i.get());
      for (const PickleRef& p : {v.state, v.storage})
        if (p) out.push_back(p.get());
      return out;
    };
    struct Frame {
      const PickleValue* value;
      std::vector<const PickleValue*> children;
      std::size_t next = 0;
      int deepest = 0;
    };
    std::vector<PickleRef> roots = made_;
    roots.insert(roots.end(), stack_.begin(), stack_.end());  // a persistent value is not made here
    for (const PickleRef& root : roots) {
      if (depth.count(root.get())) continue;
      std::vector<Frame> path{{root.get(), children(*root)}};
      depth[root.get()] = kOnPath;
      while (!path.empty()) {
        Frame& f = path.back();
        if (f.next == f.children.size()) {
          const int d = f.deepest + 1;
          if (d > kMaxDepth) too_deep(where);
          depth[f.value] = d;
          path.pop_back();
          if (!path.empty()) path.back().deepest = std::max(path.back().deepest, d);
          continue;
        }
        const PickleValue* c = f.children[f.next++];
        const auto it = depth.find(c);
        if (it == depth.end()) {
          if (path.size() >= kMaxDepth) too_deep(where);
          depth[c] = kOnPath;
          path.push_back({c, children(*c)});
        } else if (it->second == kOnPath) {
          fail(where, "a value that contains itself (only trees of values are read)");
        } else {
          f.deepest = std::max(f.deepest, it->second);
        }
      }
    }
    acyclic_ = true;
  }
  [[noreturn]] void too_deep(std::size_t where) const {
    fail(where, "values nested deeper than " + std::to_string(kMaxDepth) + " levels");
  }

  [[noreturn]] void fail(std::size_t where, const std::string& what) const {
    throw FileError(source_, "pickle at byte " + std::to_string(where) + ": " + what);
  }

  std::string_view take(std::size_t n) {
    if (n > data_.size() - at_) fail(at_, "the data ends inside an opcode");
    const std::string_view out = data_.substr(at_, n);
    at_ += n;
    return out;
  }
  std::uint64_t unsigned_le(std::size_t n) {
    const std::string_view bytes = take(n);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[i])) << (8 * i);
    return v;
  }
  std::string line() {
    const std::size_t end = data_.find('\n', at_);
    if (end == std::string_view::npos) fail(at_, "GLOBAL without its newline");
    std::string out(data_.substr(at_, end - at_));
    at_ = end + 1;
    return out;
  }

  PickleRef pop(std::size_t where) {
    if (stack_.size() <= floor()) fail(where, "the stack is empty");
    PickleRef v = stack_.back();
    stack_.pop_back();
    return v;
  }
  PickleRef& top(std::size_t where) {
    if (stack_.size() <= floor()) fail(where, "the stack is empty");
    return stack_.back();
  }
  std::size_t floor() const { return marks_.empty() ? 0 : marks_.back(); }
  // The values above the last mark, which is removed.
  std::vector<PickleRef> pop_mark(std::size_t where) {
    if (marks_.empty()) fail(where, "no MARK to pop to");
    const std::size_t mark = marks_.back();
    marks_.pop_back();
    std::vector<PickleRef> out(stack_.begin() + static_cast<std::ptrdiff_t>(mark), stack_.end());
    stack_.resize(mark);
    return out;
  }
  void push(PickleRef v) { stack_.push_back(std::move(v)); }
  void push_text(std::size_t n) {
    PickleRef v = make(Kind::kString);
    v->text = std::string(take(n));
    push(v);
  }
  void push_int(std::int64_t i) {
    PickleRef v = make(Kind::kInt);
    v->integer = i;
    push(v);
  }
  void memo_put(std::uint64_t key, std::size_t where) { memo_[key] = top(where); }
  void memo_get(std::uint64_t key, std::size_t where) {
    const auto it = memo_.find(key);
    if (it == memo_.end()) fail(where, "memo entry " + std::to_string(key) + " was never stored");
    push(it->second);
  }
  PickleRef tuple_of(std::vector<PickleRef> items) {
    PickleRef t = make(Kind::kTuple);
    t->items = std::move(items);
    return t;
  }
  void add_items(PickleRef& container, std::vector<PickleRef> items, std::size_t where) {
    if (container->kind == Kind::kList) {
      for (PickleRef& i : items) container->items.push_back(std::move(i));
    } else if (container->kind == Kind::kDict) {
      if (items.size() % 2) fail(where, "SETITEMS with an odd number of values");
      for (std::size_t i = 0; i < items.size(); i += 2) {
        bool replaced = false;  // a key set again replaces its value, as in a Python dict
        if (items[i]->kind == Kind::kString)
          for (std::size_t k = 0; k + 1 < container->items.size() && !replaced; k += 2)
            if (container->items[k]->kind == Kind::kString &&
                container->items[k]->text == items[i]->text)
              container->items[k + 1] = items[i + 1], replaced = true;
        if (!replaced) container->items.insert(container->items.end(), {items[i], items[i + 1]});
      }
    } else {
      fail(where, "items added to a value that is neither a list nor a dict");
    }
  }

  // REDUCE: only the callables torch.save uses for its containers and tensors.
  PickleRef reduce(const PickleRef& callable, const PickleRef& args, std::size_t where) {
    if (callable->kind != Kind::kGlobal || args->kind != Kind::kTuple)
      fail(where, "REDUCE of something that is not a global with a tuple of arguments");
    const std::string& name = callable->text;
    const std::vector<PickleRef>& a = args->items;
    if (name == "collections.OrderedDict" && a.empty()) return make(Kind::kDict);
    if (name == "torch._utils._rebuild_tensor_v2" || name == "torch._utils._rebuild_tensor") {
      if (a.size() < 4 || a[2]->kind != Kind::kTuple || a[3]->kind != Kind::kTuple ||
          a[1]->kind != Kind::kInt)
        fail(where, name + " with arguments other than (storage, offset, sizes, strides, ...)");
      PickleRef t = make(Kind::kTensor);
      t->storage = a[0];
      t->storage_offset = a[1]->integer;
      for (const PickleRef& s : a[2]->items) t->sizes.push_back(integer_of(s, where));
      for (const PickleRef& s : a[3]->items) t->strides.push_back(integer_of(s, where));
      if (t->sizes.size() != t->strides.size()) fail(where, "a tensor's sizes and strides differ");
      return t;
    }
    if (name == "torch._utils._rebuild_parameter" ||
        name == "torch._utils._rebuild_parameter_with_state") {
      if (a.empty() || a[0]->kind != Kind::kTensor) fail(where, name + " without a tensor");
      return a[0];
    }
    fail(where, "refuses to call " + name + " (only torch's tensor and container rebuilders)");
  }
  std::int64_t integer_of(const PickleRef& v, std::size_t where) const {
    if (v->kind != Kind::kInt) fail(where, "a tensor size or stride is not an integer");
    return v->integer;
  }

  void step(unsigned char op, std::size_t where) {
    switch (op) {
      case 0x80:
        take(1);
        break;  // PROTO
      case 0x95:
        take(8);
        break;  // FRAME
      case 0x94:
        memo_put(memo_.size(), where);
        break;  // MEMOIZE
      case '(':
        marks_.push_back(stack_.size());
        break;  // MARK
      case '}':
        push(make(Kind::kDict));
        break;
      case ']':
        push(make(Kind::kList));
        break;
      case ')':
        push(make(Kind::kTuple));
        break;
      case 'N':
        push(make(Kind::kNone));
        break;
      case 0x88:
      case 0x89: {  // NEWTRUE, NEWFALSE
        PickleRef v = make(Kind::kBool);
        v->boolean = op == 0x88;
        push(v);
        break;
      }
      case 't':
        push(tuple_of(pop_mark(where)));
        break;  // TUPLE
      case 0x85:
      case 0x86:
      case 0x87: {  // TUPLE1..3
        std::vector<PickleRef> items(static_cast<std::size_t>(op - 0x84));
        for (std::size_t i = items.size(); i-- > 0;) items[i] = pop(where);
        push(tuple_of(std::move(items)));
        break;
      }
      case 'l': {  // LIST
        PickleRef v = make(Kind::kList);
        v->items = pop_mark(where);
        push(v);
        break;
      }
      case 'd': {  // DICT
        PickleRef v = make(Kind::kDict);
        add_items(v, pop_mark(where), where);
        push(v);
        break;
      }
      case 'a': {  // APPEND
        PickleRef item = pop(where);
        add_items(top(where), {item}, where);
        break;
      }
      case 's': {  // SETITEM
        PickleRef value = pop(where), key = pop(where);
        add_items(top(where), {key, value}, where);
        break;
      }
      case 'e':
      case 'u': {  // APPENDS, SETITEMS
        std::vector<PickleRef> items = pop_mark(where);
        add_items(top(where), std::move(items), where);
        break;
      }
      case 'q':
        memo_put(unsigned_le(1), where);
        break;  // BINPUT
      case 'r':
        memo_put(unsigned_le(4), where);
        break;  // LONG_BINPUT
      case 'h':
        memo_get(unsigned_le(1), where);
        break;  // BINGET
      case 'j':
        memo_get(unsigned_le(4), where);
        break;  // LONG_BINGET
      case 'K':
        push_int(static_cast<std::int64_t>(unsigned_le(1)));
        break;  // BININT1
      case 'M':
        push_int(static_cast<std::int64_t>(unsigned_le(2)));
        break;   // BININT2
      case 'J':  // BININT
        push_int(static_cast<std::int32_t>(static_cast<std::uint32_t>(unsigned_le(4))));
        break;
      case 0x8a: {  // LONG1: n little-endian two's-complement bytes
        const std::size_t n = unsigned_le(1);
        if (n > 8) {  // wider than 64 bits (torch's magic number): its digits in hexadecimal
          const std::string_view bytes = take(n);
          PickleRef v = make(Kind::kInt);
          static const char digits[] = "0123456789abcdef";
          for (std::size_t i = n; i-- > 0;) {
            const auto b = static_cast<unsigned char>(bytes[i]);
            for (const int nibble : {b >> 4, b & 15})
              if (!v->text.empty() || nibble) v->text += digits[nibble];
          }
          push(v);
          break;
        }
        std::uint64_t v = n ? unsigned_le(n) : 0;
        if (n > 0 && n < 8 && (v >> (8 * n - 1)) & 1) v |= ~std::uint64_t{0} << (8 * n);
        push_int(static_cast<std::int64_t>(v));
        break;
      }
      case 'G': {  // BINFLOAT: big-endian
        const std::string_view bytes = take(8);
        std::uint64_t bits = 0;
        for (const char c : bytes) bits = bits << 8 | static_cast<unsigned char>(c);
        PickleRef v = make(Kind::kFloat);
        std::memcpy(&v->real, &bits, sizeof bits);
        push(v);
        break;
      }
      case 'X':  // BINUNICODE
      case 'T':  // BINSTRING
      case 'B':  // BINBYTES
        push_text(unsigned_le(4));
        break;
      case 0x8c:  // SHORT_BINUNICODE
      case 'U':   // SHORT_BINSTRING
      case 'C':   // SHORT_BINBYTES
        push_text(unsigned_le(1));
        break;
      case 0x8d:  // BINUNICODE8
      case 0x8e:  // BINBYTES8
        push_text(unsigned_le(8));
        break;
      case 'c': {  // GLOBAL
        PickleRef v = make(Kind::kGlobal);
        const std::string module = line();
        v->text = module + "." + line();
        push(v);
        break;
      }
      case 0x93: {  // STACK_GLOBAL
        PickleRef name = pop(where), module = pop(where);
        if (name->kind != Kind::kString || module->kind != Kind::kString)
          fail(where, "STACK_GLOBAL of values that are not text");
        PickleRef v = make(Kind::kGlobal);
        v->text = module->text + "." + name->text;
        push(v);
        break;
      }
      case 'R': {  // REDUCE
        PickleRef args = pop(where), callable = pop(where);
        push(reduce(callable, args, where));
        break;
      }
      case 0x81: {  // NEWOBJ: cls.__new__(cls, *args), recorded and not run
        PickleRef args = pop(where), cls = pop(where);
        if (cls->kind != Kind::kGlobal || args->kind != Kind::kTuple)
          fail(where, "NEWOBJ of something that is not a class with a tuple of arguments");
        PickleRef v = make(Kind::kObject);
        v->items.push_back(cls);
        for (const PickleRef& a : args->items) v->items.push_back(a);
        push(v);
        break;
      }
      case 'b': {  // BUILD: the state is kept, no __setstate__ is run
        PickleRef state = pop(where);
        PickleRef& object = top(where);
        if (object->kind != Kind::kObject && object->kind != Kind::kDict &&
            object->kind != Kind::kTensor)
          fail(where, "BUILD on a value that is not an object");
        object->state = state;
        break;
      }
      case 'Q': {  // BINPERSID
        PickleRef id = pop(where);
        if (!persistent_load_) fail(where, "a persistent id where none is expected");
        push(persistent_load_(id));
        break;
      }
      default: {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02x", op);
        fail(where, std::string("unknown or unsupported opcode ") + hex);
      }
    }
  }

  std::string_view data_;
  std::size_t at_;
  const std::string& source_;
  const PersistentLoad& persistent_load_;
  std::vector<PickleRef> stack_;
  std::vector<std::size_t> marks_;
  std::map<std::uint64_t, PickleRef> memo_;
  std::vector<PickleRef> made_;  // every value made, so that a failed stream frees them all
  bool acyclic_ = false;
};
}  // namespace

PickleRef read_pickle(std::string_view data, std::size_t* position, const std::string& source,
                      const PersistentLoad& persistent_load) {
  if (*position > data.size())
    throw FileError(source, "pickle at byte " + std::to_string(*position) + ": past the end");
  Reader reader(data, *position, source, persistent_load);
  PickleRef value = reader.run();
  *position = reader.position();
  return value;
}

}  // namespace vqgrasp::io
