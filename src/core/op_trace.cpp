// The thread's open op trace.
#include "vqgrasp/core/op_trace.hpp"

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::op_trace {
namespace {
thread_local Trace* open_trace = nullptr;
}

Attribute Attribute::of_int(std::string name, std::int64_t value) {
  Attribute a;
  a.name = std::move(name);
  a.kind = Kind::kInt;
  a.ints = {value};
  return a;
}

Attribute Attribute::of_ints(std::string name, std::vector<std::int64_t> values) {
  Attribute a;
  a.name = std::move(name);
  a.kind = Kind::kInts;
  a.ints = std::move(values);
  return a;
}

Attribute Attribute::of_float(std::string name, float value) {
  Attribute a;
  a.name = std::move(name);
  a.kind = Kind::kFloat;
  a.f = value;
  return a;
}

Attribute Attribute::of_string(std::string name, std::string value) {
  Attribute a;
  a.name = std::move(name);
  a.kind = Kind::kString;
  a.s = std::move(value);
  return a;
}

Input Input::int64s(std::vector<std::int64_t> values) {
  Input in;
  in.int64_constant = std::move(values);
  in.constant = true;
  return in;
}

Input Input::floats(const Tensor& values) {
  Input in;
  in.tensor = values;
  in.float_constant = true;
  return in;
}

Input Input::left_out() {
  Input in;
  in.empty = true;
  return in;
}

Trace::Trace() {
  if (open_trace != nullptr) throw Error("op trace: a trace is already open in this thread");
  open_trace = this;
}

Trace::~Trace() {
  open_trace = nullptr;
}

Suspend::Suspend() : suspended_(open_trace) {
  open_trace = nullptr;
}

Suspend::~Suspend() {
  open_trace = suspended_;
}

bool active() {
  return open_trace != nullptr;
}

void record(Node node) {
  if (open_trace != nullptr) open_trace->nodes_.push_back(std::move(node));
}

}  // namespace vqgrasp::op_trace
