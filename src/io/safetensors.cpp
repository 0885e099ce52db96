// Reading and writing safetensors files.
#include "vqgrasp/io/safetensors.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "half_float.hpp"
#include "vqgrasp/support/atomic_file.hpp"
#include "vqgrasp/support/error.hpp"

// The file format is little-endian; tensors are copied to and from memory as they are.
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "vqgrasp's safetensors reader and writer assume a little-endian host"
#endif

namespace vqgrasp::io {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {
constexpr std::uint64_t kMaxHeaderBytes = 100u << 20;

void write_u64_le(std::ostream& out, std::uint64_t v) {
  char bytes[8];
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<char>((v >> (8 * i)) & 0xff);
  out.write(bytes, 8);
}

std::uint64_t read_u64_le(const unsigned char* bytes) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | bytes[i];
  return v;
}

std::size_t dtype_bytes(const std::string& dtype) {
  if (dtype == "F32") return 4;
  if (dtype == "F64") return 8;
  if (dtype == "F16" || dtype == "BF16") return 2;
  return 0;
}

// The integers of a JSON array (shape, data_offsets), refusing any other number: nlohmann would
// cast a float such as 1e300 to an integer, which is undefined behaviour. (A negative offset or
// a size above INT64_MAX wraps here and is refused by the range checks that follow.)
template <typename T>
std::vector<T> integers(const Json& array, const std::string& where, const std::string& what) {
  if (!array.is_array()) throw FileError(where, what + " is not an array");
  std::vector<T> out;
  for (const Json& v : array) {
    if (!v.is_number_integer())
      throw FileError(where, what + " holds " + v.dump() + ", not an integer");
    out.push_back(v.get<T>());
  }
  return out;
}

void convert(const std::string& dtype, const unsigned char* src, std::int64_t n, float* dst) {
  if (dtype == "F32") {
    std::memcpy(dst, src, static_cast<std::size_t>(n) * 4);
  } else if (dtype == "F64") {
    for (std::int64_t i = 0; i < n; ++i) {
      double d;
      std::memcpy(&d, src + 8 * i, 8);
      dst[i] = static_cast<float>(d);
    }
  } else {
    for (std::int64_t i = 0; i < n; ++i) {
      const std::uint16_t h = static_cast<std::uint16_t>(src[2 * i] | (src[2 * i + 1] << 8));
      if (dtype == "F16") {
        dst[i] = detail::half_to_float(h);
      } else {
        const std::uint32_t bits = static_cast<std::uint32_t>(h) << 16;
        std::memcpy(dst + i, &bits, 4);
      }
    }
  }
}
}  // namespace

Tensor SafetensorsContents::find(const std::string& name) const {
  for (const auto& [key, tensor] : tensors)
    if (key == name) return tensor;
  return {};
}

void save_safetensors(const fs::path& path, const NamedTensors& tensors,
                      const std::map<std::string, std::string>& metadata) {
  Json header = Json::object();
  if (!metadata.empty()) {
    Json meta = Json::object();
    for (const auto& [key, value] : metadata) meta[key] = value;
    header["__metadata__"] = meta;
  }
  std::set<std::string> names;
  std::uint64_t offset = 0;
  for (const auto& [name, tensor] : tensors) {
    if (name == "__metadata__" || !names.insert(name).second)
      throw FileError(path.string(), "tensor name '" + name + "' is reserved or repeated");
    const std::uint64_t bytes = static_cast<std::uint64_t>(tensor.numel()) * 4;
    header[name] = {
        {"dtype", "F32"}, {"shape", tensor.shape()}, {"data_offsets", {offset, offset + bytes}}};
    offset += bytes;
  }
  std::string text = header.dump();
  text.append((8 - text.size() % 8) % 8, ' ');

  write_atomically(path, [&](std::ostream& out) {
    write_u64_le(out, text.size());
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    for (const auto& [name, tensor] : tensors)
      out.write(reinterpret_cast<const char*>(tensor.data()),
                static_cast<std::streamsize>(tensor.numel() * 4));
  });
}

SafetensorsContents load_safetensors(const fs::path& path,
                                     const std::vector<std::string>& accepted_dtypes) {
  const std::string where = path.string();
  if (fs::is_directory(path)) throw FileError(where, "is a folder, not a safetensors file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(where, "cannot open the file");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  if (bytes.size() < 8) throw FileError(where, "too short for a safetensors header (truncated?)");
  const std::uint64_t header_size = read_u64_le(bytes.data());
  if (header_size > kMaxHeaderBytes || header_size > bytes.size() - 8)
    throw FileError(where, "header length " + std::to_string(header_size) +
                               " exceeds the file size (truncated or not a safetensors file)");
  Json header;
  try {
    header = Json::parse(bytes.begin() + 8, bytes.begin() + 8 + static_cast<long>(header_size));
  } catch (const Json::parse_error& e) {
    // The parser's own text quotes the bytes it read, which in a corrupt file are not text.
    throw FileError(
        where, "header is not valid JSON (at byte " + std::to_string(8 + e.byte) + " of the file)");
  } catch (const Json::exception& e) {
    throw FileError(where, std::string("header is not valid JSON: ") + e.what());
  }
  if (!header.is_object()) throw FileError(where, "header is not a JSON object");
  const unsigned char* data = bytes.data() + 8 + header_size;
  const std::uint64_t data_size = bytes.size() - 8 - header_size;

  SafetensorsContents contents;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> ranges;
  for (const auto& [name, entry] : header.items()) {
    if (name == "__metadata__") {
      if (!entry.is_object()) throw FileError(where, "__metadata__ is not an object");
      for (const auto& [key, value] : entry.items()) {
        if (!value.is_string())
          throw FileError(where, "metadata value of '" + key + "' is not a string");
        contents.metadata[key] = value.get<std::string>();
      }
      continue;
    }
    try {
      const std::string dtype = entry.at("dtype").get<std::string>();
      const Shape shape =
          integers<std::int64_t>(entry.at("shape"), where, "the shape of tensor '" + name + "'");
      const auto offsets = integers<std::uint64_t>(entry.at("data_offsets"), where,
                                                   "the data offsets of tensor '" + name + "'");
      const std::size_t element = dtype_bytes(dtype);
      if (element == 0 || std::find(accepted_dtypes.begin(), accepted_dtypes.end(), dtype) ==
                              accepted_dtypes.end()) {
        std::string accepted;
        for (const std::string& d : accepted_dtypes) accepted += (accepted.empty() ? "" : ", ") + d;
        throw FileError(where, "tensor '" + name + "' is stored as " + dtype + "; " +
                                   (accepted.empty() ? "no dtype" : accepted) +
                                   (element == 0 ? " can be read" : " is accepted here"));
      }
      if (offsets.size() != 2 || offsets[0] > offsets[1] || offsets[1] > data_size)
        throw FileError(where, "tensor '" + name + "' has data offsets that do not fit the file (" +
                                   std::to_string(data_size) + " data bytes; truncated?)");
      // The element count, bounded by the file's data before anything is allocated.
      std::uint64_t n = 1;
      for (const std::int64_t d : shape) {
        if (d < 0 || (d > 0 && n > data_size / element / static_cast<std::uint64_t>(d)))
          throw FileError(where, "tensor '" + name + "' has shape " + shape_string(shape) +
                                     ", which does not fit in the file's " +
                                     std::to_string(data_size) + " data bytes");
        n = d == 0 ? 0 : n * static_cast<std::uint64_t>(d);
      }
      if (offsets[1] - offsets[0] != n * element)
        throw FileError(where, "tensor '" + name + "' has data offsets that do not fit its shape " +
                                   shape_string(shape) + " or the file (truncated?)");
      ranges.emplace_back(offsets[0], offsets[1]);
      Tensor t = Tensor::empty(shape);
      convert(dtype, data + offsets[0], static_cast<std::int64_t>(n), t.data());
      contents.tensors.emplace_back(name, std::move(t));
      contents.dtypes[name] = dtype;
    } catch (const Json::exception& e) {
      throw FileError(where, "entry '" + name + "' is malformed: " + e.what());
    }
  }
  std::sort(ranges.begin(), ranges.end());
  for (std::size_t i = 1; i < ranges.size(); ++i)
    if (ranges[i].first < ranges[i - 1].second)
      throw FileError(where, "tensors' data ranges overlap (corrupted file)");
  return contents;
}

}  // namespace vqgrasp::io
