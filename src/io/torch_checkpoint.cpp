// torch.save's two file formats, their storages, and the tensors of a state dict or a module.
#include "vqgrasp/io/torch_checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "half_float.hpp"
#include "vqgrasp/io/torch_pickle.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::io {
namespace {
using Kind = PickleValue::Kind;

// A storage as the pickle names it: its key, element type and element count.
struct StorageInfo {
  std::string key, type;
  std::int64_t numel = 0;
  std::string_view bytes;  // its data, once located
};

std::size_t element_size(const std::string& type, const std::string& source) {
  static const std::map<std::string, std::size_t> sizes = {
      {"torch.FloatStorage", 4},    {"torch.DoubleStorage", 8}, {"torch.HalfStorage", 2},
      {"torch.BFloat16Storage", 2}, {"torch.LongStorage", 8},   {"torch.IntStorage", 4},
      {"torch.ShortStorage", 2},    {"torch.CharStorage", 1},   {"torch.ByteStorage", 1},
      {"torch.BoolStorage", 1}};
  const auto it = sizes.find(type);
  if (it == sizes.end()) throw FileError(source, "unsupported storage type " + type);
  return it->second;
}

float element(const StorageInfo& s, std::int64_t i) {
  const char* p = s.bytes.data();
  const auto at = [&](auto value) {
    std::memcpy(&value, p + static_cast<std::size_t>(i) * sizeof value, sizeof value);
    return value;
  };
  const std::string& t = s.type;
  if (t == "torch.FloatStorage") return at(float{});
  if (t == "torch.DoubleStorage") return static_cast<float>(at(double{}));
  if (t == "torch.HalfStorage") return detail::half_to_float(at(std::uint16_t{}));
  if (t == "torch.BFloat16Storage") {
    const std::uint32_t bits = static_cast<std::uint32_t>(at(std::uint16_t{})) << 16;
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  }
  if (t == "torch.LongStorage") return static_cast<float>(at(std::int64_t{}));
  if (t == "torch.IntStorage") return static_cast<float>(at(std::int32_t{}));
  if (t == "torch.ShortStorage") return static_cast<float>(at(std::int16_t{}));
  if (t == "torch.CharStorage") return static_cast<float>(at(std::int8_t{}));
  return static_cast<float>(at(std::uint8_t{}));  // ByteStorage, BoolStorage
}

// Reads the persistent ids torch writes: for storages ('storage', type, key, location, numel, ...),
// remembered by key; for a pickled module's classes ('module', class, file, source).
class Storages {
 public:
  explicit Storages(const std::string& source) : source_(source) {}

  PickleRef load(const PickleRef& id) {
    // torch.save(module) also names each module class's source: ('module', class, file, source).
    if (id->kind == Kind::kTuple && id->items.size() == 4 && id->items[0]->kind == Kind::kString &&
        id->items[0]->text == "module" && id->items[1]->kind == Kind::kGlobal)
      return id->items[1];
    if (id->kind != Kind::kTuple || id->items.size() < 5 || id->items[0]->kind != Kind::kString ||
        id->items[0]->text != "storage" || id->items[1]->kind != Kind::kGlobal ||
        id->items[2]->kind != Kind::kString || id->items[4]->kind != Kind::kInt)
      throw FileError(source_,
                      "a persistent id that is not torch's ('storage', type, key, "
                      "location, size)");
    StorageInfo info{id->items[2]->text, id->items[1]->text, id->items[4]->integer, {}};
    if (info.numel < 0) throw FileError(source_, "storage " + info.key + " has a negative size");
    element_size(info.type, source_);
    const auto it = by_key_.find(info.key);
    if (it == by_key_.end()) {
      by_key_.emplace(info.key, info);
      order_.push_back(info.key);
    } else if (it->second.type != info.type || it->second.numel != info.numel) {
      throw FileError(source_, "storage " + info.key + " is named with two types or sizes");
    }
    PickleRef v = std::make_shared<PickleValue>();
    v->kind = Kind::kString;
    v->text = info.key;
    return v;
  }
  StorageInfo& at(const std::string& key) {
    const auto it = by_key_.find(key);
    if (it == by_key_.end()) throw FileError(source_, "no storage " + key);
    return it->second;
  }
  const std::vector<std::string>& keys() const { return order_; }

 private:
  const std::string& source_;
  std::map<std::string, StorageInfo> by_key_;
  std::vector<std::string> order_;
};

// A tensor view gathered from its storage into a contiguous float32 tensor.
Tensor gather(const PickleValue& view, Storages& storages, const std::string& name,
              const std::string& source, std::string* type) {
  if (!view.storage || view.storage->kind != Kind::kString)
    throw FileError(source, name + ": a tensor without a storage");
  const StorageInfo& s = storages.at(view.storage->text);
  *type = s.type;
  const std::string where = source + ": " + name;
  const std::size_t esize = element_size(s.type, source);
  if (s.bytes.size() % esize != 0 || s.bytes.size() / esize != static_cast<std::size_t>(s.numel))
    throw FileError(source, name + ": storage " + s.key + " holds " +
                                std::to_string(s.bytes.size()) + " bytes, not " +
                                std::to_string(s.numel) + " elements");
  if (view.sizes.size() > 32) throw FileError(source, name + ": a view of more than 32 dimensions");
  // The furthest element the view reaches must lie inside the storage.
  std::int64_t numel = 1, last = view.storage_offset;
  for (std::size_t d = 0; d < view.sizes.size(); ++d) {
    const std::int64_t size = view.sizes[d], stride = view.strides[d];
    if (size < 0 || stride < 0) throw FileError(source, name + ": a negative size or stride");
    if (size == 0) numel = 0;
    if (size > 0 && numel > 0 && size > (std::int64_t{1} << 40) / numel)
      throw FileError(source, name + ": a view of more than 2^40 elements");
    numel *= size;
    if (size > 0 && stride > 0 && size - 1 > ((std::int64_t{1} << 50) - last) / stride)
      throw FileError(source, name + ": a view beyond any storage");
    last += size > 0 ? (size - 1) * stride : 0;
  }
  if (numel > 16 * s.numel + 1024)  // only zero strides can repeat elements
    throw FileError(source, name + ": a view of " + std::to_string(numel) +
                                " elements of a storage of " + std::to_string(s.numel));
  if (view.storage_offset < 0 || (numel > 0 && last >= s.numel))
    throw FileError(source, name + ": the view reaches element " + std::to_string(last) +
                                " of a storage of " + std::to_string(s.numel));
  Shape shape(view.sizes.begin(), view.sizes.end());
  Tensor out = Tensor::zeros(shape);
  float* dst = out.data();
  std::vector<std::int64_t> index(view.sizes.size(), 0);
  for (std::int64_t i = 0; i < numel; ++i) {
    std::int64_t offset = view.storage_offset;
    for (std::size_t d = 0; d < index.size(); ++d) offset += index[d] * view.strides[d];
    dst[i] = element(s, offset);
    for (std::size_t d = index.size(); d-- > 0;) {
      if (++index[d] < view.sizes[d]) break;
      index[d] = 0;
    }
  }
  return out;
}

// The tensors under `value` with their dotted names: a dict of tensors, or a module's
// _parameters, _buffers and _modules (in that order, as state_dict() lists them).
void collect(const PickleRef& value, const std::string& prefix, int depth, std::size_t* visits,
             std::vector<std::pair<std::string, PickleRef>>& out, const std::string& source) {
  if (depth > 64) throw FileError(source, "modules nested more than 64 deep (or a cycle)");
  if (++*visits > 1000000 || out.size() > 100000)
    throw FileError(source, "more than a million modules or 100,000 tensors");
  if (prefix.size() > 4096) throw FileError(source, "a name longer than 4096 characters");
  if (value->kind == Kind::kTensor) {
    out.emplace_back(prefix, value);
    return;
  }
  const PickleRef state = value->kind == Kind::kObject ? value->state : nullptr;
  if (state && state->kind == Kind::kDict && state->find("_modules")) {
    for (const char* part : {"_parameters", "_buffers"})
      if (const PickleRef d = state->find(part); d && d->kind == Kind::kDict)
        for (std::size_t i = 0; i + 1 < d->items.size(); i += 2)
          if (d->items[i + 1]->kind == Kind::kTensor)  // None: an absent parameter
            out.emplace_back(prefix + d->items[i]->text, d->items[i + 1]);
    if (const PickleRef m = state->find("_modules"); m && m->kind == Kind::kDict)
      for (std::size_t i = 0; i + 1 < m->items.size(); i += 2)
        collect(m->items[i + 1], prefix + m->items[i]->text + ".", depth + 1, visits, out, source);
    return;
  }
  if (value->kind == Kind::kDict)
    for (std::size_t i = 0; i + 1 < value->items.size(); i += 2)
      if (value->items[i]->kind == Kind::kString && value->items[i + 1]->kind == Kind::kTensor)
        out.emplace_back(prefix + value->items[i]->text, value->items[i + 1]);
}

// The object's tensors: a module, a state dict, or a state dict under a usual key.
TorchCheckpoint tensors_of(const PickleRef& root, Storages& storages, const std::string& format,
                           const std::string& source) {
  TorchCheckpoint out;
  out.format = format;
  PickleRef object = root;
  if (root->kind == Kind::kDict)
    for (const char* key : {"state_dict", "model_state_dict", "model", "net"})
      if (const PickleRef inner = root->find(key); inner && inner->kind != Kind::kNone) {
        object = inner;
        break;
      }
  out.root = object->kind == Kind::kObject ? object->items.front()->text : "state_dict";
  std::vector<std::pair<std::string, PickleRef>> found;
  std::size_t visits = 0;
  collect(object, "", 0, &visits, found, source);
  if (found.empty())
    throw FileError(source, "holds no tensors (neither a state dict nor a module)");
  for (const auto& [name, view] : found) {
    std::string type;
    out.tensors.emplace_back(name, gather(*view, storages, name, source, &type));
    out.storage_types.push_back(type);
  }
  return out;
}

std::int64_t as_int(const PickleRef& v, const std::string& what, const std::string& source) {
  if (v->kind != Kind::kInt) throw FileError(source, what + " is not an integer");
  return v->integer;
}

// The legacy stream: magic number, protocol version, system info, the object, its storage keys,
// then per key an int64 element count and the raw little-endian elements.
TorchCheckpoint read_legacy(const std::string& bytes, const std::string& source) {
  std::size_t at = 0;
  const std::string_view data(bytes);
  const PickleRef magic = read_pickle(data, &at, source);
  if (magic->kind != Kind::kInt || magic->text != "1950a86a20f9469cfc6c")
    throw FileError(source, "not a PyTorch file (the magic number differs)");
  const std::int64_t protocol = as_int(read_pickle(data, &at, source), "the protocol", source);
  if (protocol != 1001)
    throw FileError(source, "PyTorch legacy protocol " + std::to_string(protocol) + ", not 1001");
  const PickleRef info = read_pickle(data, &at, source);
  if (const PickleRef little = info->find("little_endian");
      !little || little->kind != Kind::kBool || !little->boolean)
    throw FileError(source, "written on a big-endian machine (or no system information)");
  Storages storages(source);
  const PickleRef root =
      read_pickle(data, &at, source, [&](const PickleRef& id) { return storages.load(id); });
  const PickleRef keys = read_pickle(data, &at, source);
  if (keys->kind != Kind::kList) throw FileError(source, "the storage keys are not a list");
  for (const PickleRef& key : keys->items) {
    if (key->kind != Kind::kString) throw FileError(source, "a storage key is not text");
    StorageInfo& s = storages.at(key->text);
    if (bytes.size() - at < 8) throw FileError(source, "truncated before storage " + s.key);
    std::int64_t count = 0;
    std::memcpy(&count, bytes.data() + at, 8);
    at += 8;
    if (count != s.numel)
      throw FileError(source, "storage " + s.key + " holds " + std::to_string(count) +
                                  " elements where its tensors say " + std::to_string(s.numel));
    const std::size_t esize = element_size(s.type, source);
    if (count < 0 || static_cast<std::size_t>(count) > (bytes.size() - at) / esize)
      throw FileError(source, "truncated inside storage " + s.key);
    const std::size_t size = static_cast<std::size_t>(count) * esize;
    s.bytes = data.substr(at, size);
    at += size;
  }
  return tensors_of(root, storages, "legacy", source);
}

// The stored (uncompressed) entries of a zip archive, by name, from its central directory.
std::map<std::string, std::string_view> zip_entries(const std::string& bytes,
                                                    const std::string& source) {
  const auto u16 = [&](std::size_t at) {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at])) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 1])) << 8;
  };
  const auto u32 = [&](std::size_t at) { return u16(at) | u16(at + 2) << 16; };
  if (bytes.size() < 22) throw FileError(source, "too short for a zip archive");
  std::size_t end = bytes.size() - 22;  // the end-of-central-directory record
  while (u32(end) != 0x06054b50u) {
    if (end == 0 || bytes.size() - end > 22 + 65535)
      throw FileError(source, "no zip end-of-central-directory record");
    --end;
  }
  const std::size_t count = u16(end + 10), directory = u32(end + 16);
  if (directory == 0xffffffffu || count == 0xffff)
    throw FileError(source, "a zip64 archive (over 4 GiB), which is not supported");
  std::map<std::string, std::string_view> entries;
  std::size_t at = directory;
  for (std::size_t i = 0; i < count; ++i) {
    if (at > end || end - at < 46 || u32(at) != 0x02014b50u)
      throw FileError(source, "zip central directory entry " + std::to_string(i) + " is corrupt");
    const std::uint32_t method = u16(at + 10), size = u32(at + 20), stored = u32(at + 24);
    const std::size_t name_length = u16(at + 28), extra = u16(at + 30), comment = u16(at + 32);
    const std::size_t local = u32(at + 42);
    if (end - at - 46 < name_length) throw FileError(source, "a zip entry name runs past its end");
    const std::string name = bytes.substr(at + 46, name_length);
    if (method != 0 || size != stored)
      throw FileError(source, "zip entry " + name + " is compressed (torch stores entries as is)");
    if (local > bytes.size() || bytes.size() - local < 30 || u32(local) != 0x04034b50u)
      throw FileError(source, "zip entry " + name + ": no local header where it should be");
    const std::size_t data = local + 30 + u16(local + 26) + u16(local + 28);
    if (data > bytes.size() || bytes.size() - data < size)
      throw FileError(source, "zip entry " + name + " runs past the end of the file");
    entries[name] = std::string_view(bytes).substr(data, size);
    at += 46 + name_length + extra + comment;
  }
  return entries;
}

TorchCheckpoint read_zip(const std::string& bytes, const std::string& source) {
  const std::map<std::string, std::string_view> entries = zip_entries(bytes, source);
  std::string prefix;
  for (const auto& [name, data] : entries)
    if (name.size() >= 9 && name.compare(name.size() - 9, 9, "/data.pkl") == 0 &&
        name.find('/') == name.size() - 9)
      prefix = name.substr(0, name.size() - 8);
  if (prefix.empty()) throw FileError(source, "a zip archive without <name>/data.pkl");
  Storages storages(source);
  const std::string_view pickle = entries.at(prefix + "data.pkl");
  std::size_t at = 0;
  const PickleRef root =
      read_pickle(pickle, &at, source, [&](const PickleRef& id) { return storages.load(id); });
  for (const std::string& key : storages.keys()) {
    const auto it = entries.find(prefix + "data/" + key);
    if (it == entries.end()) throw FileError(source, "no entry " + prefix + "data/" + key);
    storages.at(key).bytes = it->second;
  }
  return tensors_of(root, storages, "zip", source);
}
}  // namespace

TorchCheckpoint parse_torch_checkpoint(const std::string& bytes, const std::string& source) {
  if (bytes.compare(0, 4, "PK\x03\x04") == 0) return read_zip(bytes, source);
  if (bytes.empty() || static_cast<unsigned char>(bytes[0]) != 0x80)
    throw FileError(source, "neither a PyTorch zip archive nor a legacy PyTorch file");
  return read_legacy(bytes, source);
}

TorchCheckpoint read_torch_checkpoint(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path.string(), "cannot open");
  std::ostringstream content;
  content << in.rdbuf();
  return parse_torch_checkpoint(content.str(), path.string());
}

}  // namespace vqgrasp::io
