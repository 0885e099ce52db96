// mse_loss and smooth_l1_loss, forward accumulated in double, with their backward functions.
#include "vqgrasp/core/loss.hpp"

#include <cmath>

#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/profiler.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
namespace {
void check_same(const Tensor& a, const Tensor& b, const char* op) {
  if (a.shape() != b.shape())
    throw ShapeError(std::string(op) + ": input shape " + shape_string(a.shape()) +
                     " differs from target shape " + shape_string(b.shape()));
}

// Loss = mean(f(d)); gradient wrt input = f'(d) * g / n, wrt target the negative.
template <typename Value, typename Slope>
Tensor mean_pointwise_loss(const Tensor& input, const Tensor& target, const char* op, Value value,
                           Slope slope) {
  profiler::Scope scope(op);
  check_same(input, target, op);
  const std::int64_t n = input.numel();
  const float* pi = input.data();
  const float* pt = target.data();
  double total = 0.0;
#pragma omp parallel for reduction(+ : total) if (n > 65536)
  for (std::int64_t i = 0; i < n; ++i) total += value(pi[i] - pt[i]);
  Tensor out = Tensor::scalar(static_cast<float>(total / static_cast<double>(n)));
  return autograd::record(
      out, op, {input, target},
      [id = input.detach(), td = target.detach(), slope](const Tensor& g, const auto& need) {
        const std::int64_t count = id.numel();
        const float scale = g.item() / static_cast<float>(count);
        Tensor grad_input = Tensor::empty(id.shape());
        const float* a = id.data();
        const float* b = td.data();
        float* gi = grad_input.data();
#pragma omp parallel for if (count > 65536)
        for (std::int64_t i = 0; i < count; ++i) gi[i] = scale * slope(a[i] - b[i]);
        Tensor grad_target;
        if (need[1]) {
          grad_target = Tensor::empty(id.shape());
          for (std::int64_t i = 0; i < count; ++i) grad_target.data()[i] = -gi[i];
        }
        return std::vector<Tensor>{need[0] ? grad_input : Tensor(), grad_target};
      });
}
}  // namespace

Tensor mse_loss(const Tensor& input, const Tensor& target) {
  return mean_pointwise_loss(
      input, target, "mse_loss", [](float d) { return static_cast<double>(d) * d; },
      [](float d) { return 2.0f * d; });
}

Tensor smooth_l1_loss(const Tensor& input, const Tensor& target, float beta) {
  if (!(beta > 0.0f)) throw ValueError("smooth_l1_loss: beta must be positive");
  return mean_pointwise_loss(
      input, target, "smooth_l1_loss",
      [beta](float d) {
        const double a = std::fabs(d);
        return a < beta ? 0.5 * a * a / beta : a - 0.5 * beta;
      },
      [beta](float d) {
        return std::fabs(d) < beta ? d / beta : (d > 0.0f ? 1.0f : (d < 0.0f ? -1.0f : 0.0f));
      });
}

}  // namespace vqgrasp
