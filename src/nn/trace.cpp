// ShapeTrace: a thread-local collector of module outputs.
#include "vqgrasp/nn/trace.hpp"

#include "vqgrasp/nn/module.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::nn {
namespace {
thread_local ShapeTrace* active_trace = nullptr;
}

ShapeTrace::ShapeTrace() {
  if (active_trace) throw Error("ShapeTrace: a trace is already active in this thread");
  active_trace = this;
}

ShapeTrace::~ShapeTrace() {
  active_trace = nullptr;
}

void trace_output(const Module& module, const Tensor& output) {
  if (!active_trace) return;
  active_trace->calls_.push_back(
      {module.path(), module.type_name(), output.shape(), module.own_parameter_count()});
}

}  // namespace vqgrasp::nn
