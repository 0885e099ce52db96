// index_select and its scatter-add backward.
#include "vqgrasp/core/index.hpp"

#include <algorithm>

#include "shape_helpers.hpp"
#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {

Tensor index_select(const Tensor& x, std::int64_t dim, const Tensor& index) {
  const std::int64_t d = detail::normalise_dim(dim, x.dim(), "index_select", x.shape());
  if (index.dim() != 1)
    throw ShapeError("index_select: index must be 1-d, got shape " + shape_string(index.shape()));
  const Shape& s = x.shape();
  const std::int64_t outer = detail::outer_size(s, d), inner = detail::inner_size(s, d);
  const std::int64_t n = s[static_cast<std::size_t>(d)];
  const std::int64_t m = index.numel();
  std::vector<std::int64_t> rows(static_cast<std::size_t>(m));
  for (std::int64_t i = 0; i < m; ++i) {
    const float v = index.data()[i];
    const auto r = static_cast<std::int64_t>(v);
    if (static_cast<float>(r) != v || r < 0 || r >= n)
      throw ShapeError("index_select: index " + std::to_string(v) + " out of range [0, " +
                       std::to_string(n) + ") for shape " + shape_string(s));
    rows[static_cast<std::size_t>(i)] = r;
  }
  Shape out_shape = s;
  out_shape[static_cast<std::size_t>(d)] = m;
  Tensor out = Tensor::empty(out_shape);
#pragma omp parallel for if (outer * m * inner > 65536)
  for (std::int64_t o = 0; o < outer; ++o)
    for (std::int64_t i = 0; i < m; ++i)
      std::copy_n(x.data() + (o * n + rows[static_cast<std::size_t>(i)]) * inner, inner,
                  out.data() + (o * m + i) * inner);
  return autograd::record(out, "index_select", {x, index},
                          [rows, outer, inner, n, m, s](const Tensor& g, const auto& need) {
                            if (need[1])
                              throw Error("index_select: no gradient with respect to the index");
                            Tensor gx = Tensor::zeros(s);
                            for (std::int64_t o = 0; o < outer; ++o)
                              for (std::int64_t i = 0; i < m; ++i) {
                                const float* src = g.data() + (o * m + i) * inner;
                                float* dst =
                                    gx.data() + (o * n + rows[static_cast<std::size_t>(i)]) * inner;
                                for (std::int64_t j = 0; j < inner; ++j) dst[j] += src[j];
                              }
                            return std::vector<Tensor>{gx, Tensor()};
                          });
}

}  // namespace vqgrasp
