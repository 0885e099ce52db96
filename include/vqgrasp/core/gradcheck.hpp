// gradcheck: compares the gradients autodiff computes for a function of tensors with central
// differences, input by input and element by element. Every op and layer test calls it.
//
// The function's output y is projected onto a fixed random tensor R, L = sum(y * R) (summed in
// double), so one backward pass checks all outputs at once. Tensors are float32, so the step is
// large (1e-2 by default): for linear ops central differences are then exact up to the rounding
// of the outputs the perturbed element touches, and for smooth ops the truncation error is
// O(step^2). An element where the estimates at step and step/2 disagree is a kink (ReLU at 0,
// a max-pool tie) and is skipped and counted, never compared.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {

struct GradcheckOptions {
  double step = 1e-2;
  double rtol = 1e-2;
  double atol = 1e-3;
  /// Elements checked per input at most (chosen evenly spread); 0 means all.
  std::int64_t max_elements_per_input = 0;
  std::uint64_t seed = 7;
};

struct GradcheckResult {
  bool ok = true;
  std::int64_t checked = 0;
  std::int64_t skipped_kinks = 0;
  double max_abs_error = 0.0;
  std::string report;  ///< the first mismatches: input, element, analytic, numeric
};

using TensorFunction = std::function<Tensor(const std::vector<Tensor>&)>;

/// Checks d sum(f(inputs) * R) / d inputs[i] for every input that requires grad.
GradcheckResult gradcheck(const TensorFunction& f, const std::vector<Tensor>& inputs,
                          const GradcheckOptions& options = {});

}  // namespace vqgrasp
