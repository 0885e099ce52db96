// Reductions: sums and means (accumulated in double), argmin, and the broadcast-undoing sum_to.
#include "vqgrasp/core/reduce.hpp"

#include <algorithm>

#include "shape_helpers.hpp"
#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/elementwise.hpp"
#include "vqgrasp/core/profiler.hpp"
#include "vqgrasp/core/shape_ops.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
namespace {
// Sums x into a tensor of shape `target` (x's rank, size 1 where summed), no history.
Tensor sum_into(const Tensor& x, const Shape& target) {
  std::vector<double> acc(static_cast<std::size_t>(shape_numel(target)), 0.0);
  const float* px = x.data();
  detail::for_each_broadcast(x.shape(), detail::broadcast_strides(x.shape(), x.shape()),
                             detail::broadcast_strides(target, x.shape()),
                             [&](std::int64_t, std::int64_t ix, std::int64_t it) {
                               acc[static_cast<std::size_t>(it)] += px[ix];
                             });
  Tensor out = Tensor::empty(target);
  std::copy(acc.begin(), acc.end(), out.data());
  return out;
}

// x's shape with `dims` set to 1, and the shape without them.
std::pair<Shape, Shape> reduced_shapes(const Shape& shape, const std::vector<std::int64_t>& dims,
                                       const char* op) {
  Shape keep = shape;
  std::vector<bool> reduced(shape.size(), false);
  for (std::int64_t d : dims) {
    const auto k = static_cast<std::size_t>(
        detail::normalise_dim(d, static_cast<std::int64_t>(shape.size()), op, shape));
    reduced[k] = true;
    keep[k] = 1;
  }
  Shape squeezed;
  for (std::size_t k = 0; k < shape.size(); ++k)
    if (!reduced[k]) squeezed.push_back(shape[k]);
  return {keep, squeezed};
}

Tensor expand_to(const Tensor& g, const Shape& keep, const Shape& shape) {
  Tensor out = Tensor::zeros(shape);
  add_(out, reshape(g, keep));
  return out;
}
}  // namespace

Tensor sum(const Tensor& x) {
  std::vector<std::int64_t> all(static_cast<std::size_t>(x.dim()));
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = static_cast<std::int64_t>(k);
  return sum(x, all, false);
}

Tensor sum(const Tensor& x, const std::vector<std::int64_t>& dims, bool keepdim) {
  profiler::Scope scope("sum");
  const auto [keep, squeezed] = reduced_shapes(x.shape(), dims, "sum");
  Tensor out = sum_into(x, keep);
  out.impl()->shape = keepdim ? keep : squeezed;
  return autograd::record(out, "sum", {x},
                          [keep = keep, shape = x.shape()](const Tensor& g, const auto&) {
                            return std::vector<Tensor>{expand_to(g, keep, shape)};
                          });
}

Tensor mean(const Tensor& x) {
  return mul(sum(x), 1.0f / static_cast<float>(x.numel()));
}

Tensor mean(const Tensor& x, const std::vector<std::int64_t>& dims, bool keepdim) {
  const auto [keep, squeezed] = reduced_shapes(x.shape(), dims, "mean");
  const std::int64_t count = x.numel() / std::max<std::int64_t>(1, shape_numel(keep));
  return mul(sum(x, dims, keepdim), 1.0f / static_cast<float>(count));
}

Tensor argmin(const Tensor& x, std::int64_t dim, bool keepdim) {
  const std::int64_t d = detail::normalise_dim(dim, x.dim(), "argmin", x.shape());
  const Shape& s = x.shape();
  const std::int64_t outer = detail::outer_size(s, d), inner = detail::inner_size(s, d);
  const std::int64_t n = s[static_cast<std::size_t>(d)];
  if (n == 0) throw ShapeError("argmin over an empty dim of shape " + shape_string(s));
  const auto [keep, squeezed] = reduced_shapes(s, {d}, "argmin");
  Tensor out = Tensor::empty(keepdim ? keep : squeezed);
  const float* px = x.data();
  float* po = out.data();
#pragma omp parallel for if (outer * inner > 4096)
  for (std::int64_t o = 0; o < outer; ++o)
    for (std::int64_t i = 0; i < inner; ++i) {
      const float* base = px + o * n * inner + i;
      std::int64_t best = 0;
      for (std::int64_t k = 1; k < n; ++k)
        if (base[k * inner] < base[best * inner]) best = k;
      po[o * inner + i] = static_cast<float>(best);
    }
  return out;
}

Tensor sum_to(const Tensor& x, const Shape& shape) {
  if (x.shape() == shape) return x;
  if (shape.size() > x.shape().size() || broadcast_shapes(shape, x.shape(), "sum_to") != x.shape())
    throw ShapeError("sum_to: shape " + shape_string(x.shape()) + " does not reduce to " +
                     shape_string(shape));
  Shape aligned(x.shape().size() - shape.size(), 1);
  aligned.insert(aligned.end(), shape.begin(), shape.end());
  Tensor out = sum_into(x, aligned);
  out.impl()->shape = shape;
  return autograd::record(out, "sum_to", {x},
                          [aligned, full = x.shape()](const Tensor& g, const auto&) {
                            return std::vector<Tensor>{expand_to(g, aligned, full)};
                          });
}

}  // namespace vqgrasp
