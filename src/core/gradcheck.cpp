// Central-difference gradient check.
#include "vqgrasp/core/gradcheck.hpp"

#include <cmath>
#include <sstream>

#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
namespace {
double projected(const Tensor& y, const Tensor& r) {
  double total = 0.0;
  for (std::int64_t k = 0; k < y.numel(); ++k)
    total += static_cast<double>(y.data()[k]) * r.data()[k];
  return total;
}
}  // namespace

GradcheckResult gradcheck(const TensorFunction& f, const std::vector<Tensor>& inputs,
                          const GradcheckOptions& options) {
  for (const Tensor& t : inputs)
    if (t.defined() && t.requires_grad()) t.impl()->grad.reset();
  const Tensor y = f(inputs);
  if (!y.requires_grad()) throw Error("gradcheck: the function's output does not require grad");
  Generator gen(options.seed);
  const Tensor r = Tensor::uniform(y.shape(), -1.0f, 1.0f, gen);
  y.backward(r);

  GradcheckResult result;
  std::ostringstream report;
  int reported = 0;
  autograd::NoGradGuard no_grad;
  auto loss_at = [&](float* slot, float original, double delta) {
    *slot = static_cast<float>(original + delta);
    const double value = projected(f(inputs), r);
    *slot = original;
    return value;
  };
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const Tensor& input = inputs[i];
    if (!input.defined() || !input.requires_grad()) continue;
    const Tensor grad = input.grad();
    const std::int64_t n = input.numel();
    const std::int64_t count =
        options.max_elements_per_input > 0 ? std::min(n, options.max_elements_per_input) : n;
    for (std::int64_t c = 0; c < count; ++c) {
      const std::int64_t e = count == n ? c : c * n / count;
      float* slot = const_cast<float*>(input.data()) + e;
      const float original = *slot;
      const double h = options.step;
      const double numeric = (loss_at(slot, original, h) - loss_at(slot, original, -h)) / (2 * h);
      const double half = (loss_at(slot, original, h / 2) - loss_at(slot, original, -h / 2)) / h;
      const double tolerance = options.atol + options.rtol * std::fabs(numeric);
      if (std::fabs(numeric - half) > tolerance) {
        ++result.skipped_kinks;
        continue;
      }
      const double analytic = grad.defined() ? grad.data()[e] : 0.0;
      const double error = std::fabs(analytic - numeric);
      ++result.checked;
      result.max_abs_error = std::max(result.max_abs_error, error);
      if (error > tolerance) {
        result.ok = false;
        if (reported++ < 8)
          report << "input " << i << " element " << e << ": analytic " << analytic << ", numeric "
                 << numeric << "\n";
      }
    }
  }
  result.report = report.str();
  return result;
}

}  // namespace vqgrasp
