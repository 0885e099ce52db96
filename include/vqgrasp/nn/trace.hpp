// ShapeTrace: while one is alive in a thread, every module call reports its output shape and
// own parameter count, in the order the outputs are produced (what a model summary prints).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp::nn {

class Module;

struct TracedCall {
  std::string path;  ///< dotted module path
  std::string type;  ///< module type name
  Shape output_shape;
  std::int64_t parameters = 0;  ///< parameters owned directly by the module
};

/// Collects TracedCalls for its lifetime (one at a time per thread; nesting throws).
class ShapeTrace {
 public:
  ShapeTrace();
  ~ShapeTrace();
  ShapeTrace(const ShapeTrace&) = delete;
  ShapeTrace& operator=(const ShapeTrace&) = delete;

  const std::vector<TracedCall>& calls() const { return calls_; }

 private:
  friend void trace_output(const Module& module, const Tensor& output);
  std::vector<TracedCall> calls_;
};

/// Reports `output` of `module` to the active trace, if any (cheap when none is active).
void trace_output(const Module& module, const Tensor& output);

}  // namespace vqgrasp::nn
