// Reverse-mode autodiff: each tracked op records one Node (its name, its inputs, one backward
// function); Tensor::backward walks the nodes in reverse topological order, accumulating
// gradients across fan-out into the leaves. A NoGradGuard scope records nothing.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp::autograd {

/// Gradients of an op's inputs from the gradient of its output. `needed[i]` tells whether input i
/// wants one; entries for the others may be left undefined.
using BackwardFn =
    std::function<std::vector<Tensor>(const Tensor& grad_output, const std::vector<bool>& needed)>;

struct Node {
  std::string op;
  const char* part = nullptr;  ///< the profiler part it was recorded in, if any
  std::vector<std::shared_ptr<TensorImpl>> inputs;
  BackwardFn backward;  ///< empty for an op without a backward: using it throws, naming the op
  /// Set once a backward pass has run this node; it then holds neither its inputs nor the
  /// tensors its backward saved, and a second pass through it throws.
  bool walked = false;
};

/// Whether ops record history in this thread (true unless inside a NoGradGuard).
bool grad_enabled();

/// Turns recording off for its lifetime (nests).
class NoGradGuard {
 public:
  NoGradGuard();
  ~NoGradGuard();
  NoGradGuard(const NoGradGuard&) = delete;
  NoGradGuard& operator=(const NoGradGuard&) = delete;

 private:
  bool previous_;
};

/// True when grad mode is on and any of `inputs` requires grad.
bool any_requires_grad(const std::vector<Tensor>& inputs);

/// Attaches history to `output` when any input requires grad (and grad mode is on): `output`
/// then requires grad and its gradient flows to the inputs through `backward`. Returns `output`.
/// Requires: output is a fresh tensor with no history.
Tensor record(Tensor output, std::string op, const std::vector<Tensor>& inputs,
              BackwardFn backward);

/// Runs backpropagation from `root` with gradient `grad_root` (same shape as root). As PyTorch
/// without retain_graph, each node lets go of its inputs and saved tensors as soon as its
/// gradients are passed on, so activations are freed during the pass rather than after it; a
/// second backward through the same nodes throws (run the forward again).
void run_backward(const Tensor& root, const Tensor& grad_root);

}  // namespace vqgrasp::autograd
