// dropout: one mask of 0 and 1 / (1 - p) per call, kept for the backward. Each 64-bit draw
// decides two elements (its halves against p as a 32-bit threshold), in the pass that writes
// the output.
#include "vqgrasp/core/dropout.hpp"

#include <cstdint>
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
  // An element is dropped when its 32 random bits are below p 2^32 (all of them for p = 1).
  const std::uint64_t threshold = static_cast<std::uint64_t>(static_cast<double>(p) * 0x1.0p32);
  const auto decide = [&](std::uint32_t bits) {
    return static_cast<std::uint64_t>(bits) < threshold ? 0.0f : keep;
  };
  Tensor mask = Tensor::empty(x.shape()), out = Tensor::empty(x.shape());
  const float* px = x.data();
  float* pm = mask.data();
  float* po = out.data();
  const std::int64_t n = x.numel();
  for (std::int64_t i = 0; i < n; i += 2) {
    const std::uint64_t bits = gen.next_u64();
    pm[i] = decide(static_cast<std::uint32_t>(bits));
    po[i] = px[i] * pm[i];
    if (i + 1 < n) {
      pm[i + 1] = decide(static_cast<std::uint32_t>(bits >> 32));
      po[i + 1] = px[i + 1] * pm[i + 1];
    }
  }
  return autograd::record(out, "dropout", {x}, [mask](const Tensor& g, const auto&) {
    return std::vector<Tensor>{mul(g, mask)};
  });
}

}  // namespace vqgrasp
