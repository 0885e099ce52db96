// The ONNX protobuf encoding: varints, length-delimited submessages, little-endian floats. Field
// numbers are onnx.proto's (ModelProto, GraphProto, NodeProto, AttributeProto, TensorProto,
// ValueInfoProto, TypeProto); repeated scalars are written unpacked, as proto2 does.
#include "vqgrasp/io/onnx_file.hpp"

#include <cstring>

#include "vqgrasp/support/atomic_file.hpp"

namespace vqgrasp::io {
namespace {
constexpr std::int64_t kIrVersion = 7;
constexpr std::int64_t kOpset = 13;
constexpr std::int64_t kFloat = 1, kInt64 = 7;  // TensorProto.DataType

class Message {
 public:
  void varint(int field, std::uint64_t value) {
    key(field, 0);
    raw_varint(value);
  }
  void int64(int field, std::int64_t value) { varint(field, static_cast<std::uint64_t>(value)); }
  void fixed32(int field, float value) {
    key(field, 5);
    char bytes[4];
    std::memcpy(bytes, &value, 4);  // little-endian on every platform this builds for
    bytes_.append(bytes, 4);
  }
  void bytes(int field, const std::string& value) {
    key(field, 2);
    raw_varint(value.size());
    bytes_ += value;
  }
  void message(int field, const Message& m) { bytes(field, m.bytes_); }
  const std::string& str() const { return bytes_; }

 private:
  void key(int field, int wire_type) {
    raw_varint((static_cast<std::uint64_t>(field) << 3) | static_cast<std::uint64_t>(wire_type));
  }
  void raw_varint(std::uint64_t v) {
    while (v >= 0x80) {
      bytes_ += static_cast<char>((v & 0x7f) | 0x80);
      v >>= 7;
    }
    bytes_ += static_cast<char>(v);
  }
  std::string bytes_;
};

Message attribute(const op_trace::Attribute& a) {
  using Kind = op_trace::Attribute::Kind;
  Message m;
  m.bytes(1, a.name);
  switch (a.kind) {
    case Kind::kFloat:
      m.fixed32(2, a.f);
      m.varint(20, 1);
      break;
    case Kind::kInt:
      m.int64(3, a.ints.at(0));
      m.varint(20, 2);
      break;
    case Kind::kString:
      m.bytes(4, a.s);
      m.varint(20, 3);
      break;
    case Kind::kInts:
      for (const std::int64_t v : a.ints) m.int64(8, v);
      m.varint(20, 7);
      break;
  }
  return m;
}

Message node(const OnnxNode& n) {
  Message m;
  for (const std::string& input : n.inputs) m.bytes(1, input);
  for (const std::string& output : n.outputs) m.bytes(2, output);
  m.bytes(3, n.name);
  m.bytes(4, n.op_type);
  for (const op_trace::Attribute& a : n.attributes) m.message(5, attribute(a));
  return m;
}

Message tensor(const OnnxTensor& t) {
  Message m;
  for (const std::int64_t d : t.dims) m.int64(1, d);
  m.int64(2, t.int64 ? kInt64 : kFloat);
  m.bytes(8, t.name);
  std::string raw;
  if (t.int64) {
    raw.resize(t.int64s.size() * 8);
    std::memcpy(raw.data(), t.int64s.data(), raw.size());
  } else {
    raw.resize(t.floats.size() * 4);
    std::memcpy(raw.data(), t.floats.data(), raw.size());
  }
  m.bytes(9, raw);
  return m;
}

Message value_info(const OnnxValue& v) {
  Message shape;
  for (const std::int64_t d : v.shape) {
    Message dim;
    dim.int64(1, d);
    shape.message(1, dim);
  }
  Message tensor_type;
  tensor_type.int64(1, kFloat);
  tensor_type.message(2, shape);
  Message type;
  type.message(1, tensor_type);
  Message m;
  m.bytes(1, v.name);
  m.message(2, type);
  return m;
}
}  // namespace

std::string encode_onnx(const OnnxModel& model) {
  Message graph;
  for (const OnnxNode& n : model.nodes) graph.message(1, node(n));
  graph.bytes(2, model.graph_name);
  for (const OnnxTensor& t : model.initializers) graph.message(5, tensor(t));
  for (const OnnxValue& v : model.inputs) graph.message(11, value_info(v));
  for (const OnnxValue& v : model.outputs) graph.message(12, value_info(v));
  Message opset;
  opset.bytes(1, "");
  opset.int64(2, kOpset);
  Message m;
  m.int64(1, kIrVersion);
  m.bytes(2, "vqgrasp");
  m.message(7, graph);
  m.message(8, opset);
  for (const auto& [key, value] : model.metadata) {
    Message entry;
    entry.bytes(1, key);
    entry.bytes(2, value);
    m.message(14, entry);
  }
  return m.str();
}

void write_onnx(const std::filesystem::path& path, const OnnxModel& model) {
  write_text_atomically(path, encode_onnx(model));
}

}  // namespace vqgrasp::io
