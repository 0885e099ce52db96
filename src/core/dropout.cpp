// dropout: one mask of 0 and 1 / (1 - p) per call, kept for the backward.
#include "vqgrasp/core/dropout.hpp"

#include <memory>
#include <vector>

#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/elementwise.hpp"
#include "vqgrasp/core/profiler.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {

Tensor dropout(const Tensor& x, float p, Generator& gen) {
  profiler::Scope scope("dropout");
  if (!(p >= 0.0f && p <= 1.0f))
    throw ValueError("dropout: the probability must be in [0, 1], not " + std::to_string(p));
  const float keep = p < 1.0f ? 1.0f / (1.0f - p) : 0.0f;
  Tensor mask = Tensor::empty(x.shape());
  float* pm = mask.data();
  for (std::int64_t i = 0; i < mask.numel(); ++i) pm[i] = gen.uniform() < p ? 0.0f : keep;
  Tensor out = Tensor::empty(x.shape());
  const float* px = x.data();
  float* po = out.data();
  for (std::int64_t i = 0; i < out.numel(); ++i) po[i] = px[i] * pm[i];
  return autograd::record(out, "dropout", {x}, [mask](const Tensor& g, const auto&) {
    return std::vector<Tensor>{mul(g, mask)};
  });
}

}  // namespace vqgrasp
