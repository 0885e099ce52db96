// A restricted reader of Python pickles, as torch.save writes them (protocols 2 to 5): it builds a
// tree of plain values and never runs code. Classes named by the pickle are recorded, not
// imported: an object built with NEWOBJ or BUILD keeps its class name, arguments and state. The
// only callables it applies (REDUCE) are the few torch.save uses to rebuild its containers and
// tensors (collections.OrderedDict, torch._utils._rebuild_tensor_v2, _rebuild_parameter); any
// other call, an unknown opcode or a malformed stream is a FileError naming the source.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace vqgrasp::io {

struct PickleValue;
using PickleRef = std::shared_ptr<PickleValue>;

/// One value of the tree. Containers are shared (a pickle may refer to one twice).
struct PickleValue {
  enum class Kind {
    kNone,
    kBool,
    kInt,  ///< integer; one wider than 64 bits has its hexadecimal digits in text instead
    kFloat,
    kString,  ///< text or bytes
    kTuple,
    kList,
    kDict,        ///< items: key, value, key, value, ...
    kGlobal,      ///< text: "module.name" (a class or function, never imported)
    kObject,      ///< items[0]: its class (a kGlobal), items[1...]: the arguments; state: BUILD's
    kPersistent,  ///< items[0]: the persistent id (torch: a tuple naming a storage)
    kTensor,      ///< a tensor view of a storage (see TensorView)
  };
  Kind kind = Kind::kNone;
  bool boolean = false;
  std::int64_t integer = 0;
  double real = 0;
  std::string text;
  std::vector<PickleRef> items;
  PickleRef state;  ///< an object's (or a dict's) BUILD state, or null
  /// A tensor: its storage (the persistent id's value), offset, sizes and strides in elements.
  PickleRef storage;
  std::int64_t storage_offset = 0;
  std::vector<std::int64_t> sizes, strides;

  /// The value under `key` of a dict (null when absent or not a dict).
  PickleRef find(std::string_view key) const;
};

/// What a persistent id (BINPERSID) stands for: torch's storages. Called with the id's value.
using PersistentLoad = std::function<PickleRef(const PickleRef& id)>;

/// Reads one pickle from data[*position] on, up to its STOP, and advances *position past it.
/// `source` names the file in errors.
PickleRef read_pickle(std::string_view data, std::size_t* position, const std::string& source,
                      const PersistentLoad& persistent_load = {});

}  // namespace vqgrasp::io
