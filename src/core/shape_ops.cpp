// reshape, permute, concat and narrow with their backward functions.
#include "vqgrasp/core/shape_ops.hpp"

#include <algorithm>
#include <numeric>

#include "shape_helpers.hpp"
#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/op_trace.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
Tensor reshape(const Tensor& x, const Shape& shape) {
  Shape resolved = shape;
  const auto inferred = std::count(shape.begin(), shape.end(), -1);
  if (inferred > 1) throw ShapeError("reshape: more than one -1 in " + shape_string(shape));
  if (inferred == 1) {
    std::int64_t known = 1;
    for (std::int64_t d : shape)
      if (d != -1) known *= d;
    if (known == 0 || x.numel() % known != 0)
      throw ShapeError("reshape: cannot reshape " + shape_string(x.shape()) + " to " +
                       shape_string(shape));
    *std::find(resolved.begin(), resolved.end(), -1) = x.numel() / known;
  }
  if (shape_numel(resolved) != x.numel())
    throw ShapeError("reshape: cannot reshape " + shape_string(x.shape()) + " (" +
                     std::to_string(x.numel()) + " elements) to " + shape_string(shape));
  Tensor out = x.detach();
  out.impl()->shape = resolved;
  return autograd::record(out, "reshape", {x}, [in = x.shape()](const Tensor& g, const auto&) {
    return std::vector<Tensor>{reshape(g, in)};
  });
}

Tensor permute(const Tensor& x, const std::vector<std::int64_t>& order) {
  const std::int64_t rank = x.dim();
  if (static_cast<std::int64_t>(order.size()) != rank)
    throw ShapeError("permute: order of length " + std::to_string(order.size()) + " for shape " +
                     shape_string(x.shape()));
  std::vector<std::int64_t> dims(order.size());
  std::vector<bool> seen(order.size(), false);
  for (std::size_t k = 0; k < order.size(); ++k) {
    dims[k] = detail::normalise_dim(order[k], rank, "permute", x.shape());
    if (seen[static_cast<std::size_t>(dims[k])])
      throw ShapeError("permute: dim " + std::to_string(order[k]) + " repeated");
    seen[static_cast<std::size_t>(dims[k])] = true;
  }
  Shape out_shape(order.size());
  const auto in_strides = detail::contiguous_strides(x.shape());
  std::vector<std::int64_t> gather(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    out_shape[k] = x.shape()[static_cast<std::size_t>(dims[k])];
    gather[k] = in_strides[static_cast<std::size_t>(dims[k])];
  }
  Tensor out = Tensor::empty(out_shape);
  const float* px = x.data();
  float* po = out.data();
  const std::int64_t total = out.numel();
  std::vector<std::int64_t> index(order.size(), 0);
  std::int64_t offset = 0;
  for (std::int64_t o = 0; o < total; ++o) {
    po[o] = px[offset];
    for (std::size_t d = order.size(); d-- > 0;) {
      ++index[d];
      offset += gather[d];
      if (index[d] < out_shape[d]) break;
      offset -= gather[d] * out_shape[d];
      index[d] = 0;
    }
  }
  std::vector<std::int64_t> inverse(order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    inverse[static_cast<std::size_t>(dims[k])] = static_cast<std::int64_t>(k);
  return autograd::record(out, "permute", {x}, [inverse](const Tensor& g, const auto&) {
    return std::vector<Tensor>{permute(g, inverse)};
  });
}

Tensor concat(const std::vector<Tensor>& tensors, std::int64_t dim) {
  if (tensors.empty()) throw ShapeError("concat: no tensors");
  const Shape& first = tensors.front().shape();
  const std::int64_t d =
      detail::normalise_dim(dim, static_cast<std::int64_t>(first.size()), "concat", first);
  Shape out_shape = first;
  out_shape[static_cast<std::size_t>(d)] = 0;
  std::vector<std::int64_t> sizes;
  for (const Tensor& t : tensors) {
    Shape a = t.shape(), b = first;
    if (a.size() != b.size() ||
        (a[static_cast<std::size_t>(d)] = 0, b[static_cast<std::size_t>(d)] = 0, a != b))
      throw ShapeError("concat along dim " + std::to_string(dim) + ": shape " +
                       shape_string(t.shape()) + " does not fit " + shape_string(first));
    sizes.push_back(t.shape()[static_cast<std::size_t>(d)]);
    out_shape[static_cast<std::size_t>(d)] += sizes.back();
  }
  const std::int64_t outer = detail::outer_size(first, d), inner = detail::inner_size(first, d);
  Tensor out = Tensor::empty(out_shape);
  const std::int64_t out_row = out_shape[static_cast<std::size_t>(d)] * inner;
  std::int64_t start = 0;
  for (std::size_t i = 0; i < tensors.size(); ++i) {
    const std::int64_t row = sizes[i] * inner;
    for (std::int64_t o = 0; o < outer; ++o)
      std::copy_n(tensors[i].data() + o * row, row, out.data() + o * out_row + start);
    start += row;
  }
  return autograd::record(out, "concat", tensors, [sizes, outer, inner, out_row, shapes = [&] {
                            std::vector<Shape> s;
                            for (const Tensor& t : tensors) s.push_back(t.shape());
                            return s;
                          }()](const Tensor& g, const std::vector<bool>& need) {
    std::vector<Tensor> grads(sizes.size());
    std::int64_t begin = 0;
    for (std::size_t i = 0; i < sizes.size(); ++i) {
      const std::int64_t row = sizes[i] * inner;
      if (need[i]) {
        grads[i] = Tensor::empty(shapes[i]);
        for (std::int64_t o = 0; o < outer; ++o)
          std::copy_n(g.data() + o * out_row + begin, row, grads[i].data() + o * row);
      }
      begin += row;
    }
    return grads;
  });
}

Tensor narrow(const Tensor& x, std::int64_t dim, std::int64_t start, std::int64_t length) {
  const std::int64_t d = detail::normalise_dim(dim, x.dim(), "narrow", x.shape());
  const std::int64_t size = x.shape()[static_cast<std::size_t>(d)];
  if (start < 0 || length < 0 || start + length > size)
    throw ShapeError("narrow: entries " + std::to_string(start) + " to " +
                     std::to_string(start + length) + " of dim " + std::to_string(dim) +
                     " of shape " + shape_string(x.shape()));
  const std::int64_t outer = detail::outer_size(x.shape(), d),
                     inner = detail::inner_size(x.shape(), d);
  Shape out_shape = x.shape();
  out_shape[static_cast<std::size_t>(d)] = length;
  Tensor out = Tensor::empty(out_shape);
  const std::int64_t in_row = size * inner, out_row = length * inner, skip = start * inner;
  for (std::int64_t o = 0; o < outer; ++o)
    std::copy_n(x.data() + o * in_row + skip, out_row, out.data() + o * out_row);
  if (op_trace::active())
    op_trace::record({"Slice",
                      {x, op_trace::Input::int64s({start}),
                       op_trace::Input::int64s({start + length}), op_trace::Input::int64s({d})},
                      out,
                      {}});
  return autograd::record(
      out, "narrow", {x},
      [in = x.shape(), outer, in_row, out_row, skip](const Tensor& g, const auto&) {
        Tensor grad = Tensor::zeros(in);
        for (std::int64_t o = 0; o < outer; ++o)
          std::copy_n(g.data() + o * out_row, out_row, grad.data() + o * in_row + skip);
        return std::vector<Tensor>{grad};
      });
}

Tensor zero_pad(const Tensor& x, std::int64_t dim, std::int64_t before, std::int64_t after) {
  const std::int64_t d = detail::normalise_dim(dim, x.dim(), "zero_pad", x.shape());
  if (before < 0 || after < 0)
    throw ShapeError("zero_pad: " + std::to_string(before) + " and " + std::to_string(after) +
                     " entries to add to dim " + std::to_string(dim));
  if (before == 0 && after == 0) return x;
  const std::int64_t size = x.shape()[static_cast<std::size_t>(d)];
  const std::int64_t outer = detail::outer_size(x.shape(), d),
                     inner = detail::inner_size(x.shape(), d);
  Shape out_shape = x.shape();
  out_shape[static_cast<std::size_t>(d)] = before + size + after;
  Tensor out = Tensor::zeros(out_shape);
  const std::int64_t in_row = size * inner, out_row = (before + size + after) * inner,
                     skip = before * inner;
  for (std::int64_t o = 0; o < outer; ++o)
    std::copy_n(x.data() + o * in_row, in_row, out.data() + o * out_row + skip);
  if (op_trace::active()) {
    // ONNX's pads: every dim's count before, then every dim's count after.
    std::vector<std::int64_t> pads(2 * static_cast<std::size_t>(x.dim()), 0);
    pads[static_cast<std::size_t>(d)] = before;
    pads[static_cast<std::size_t>(d + x.dim())] = after;
    op_trace::record({"Pad", {x, op_trace::Input::int64s(pads)}, out, {}});
  }
  return autograd::record(
      out, "zero_pad", {x},
      [in = x.shape(), outer, in_row, out_row, skip](const Tensor& g, const auto&) {
        Tensor grad = Tensor::empty(in);
        for (std::int64_t o = 0; o < outer; ++o)
          std::copy_n(g.data() + o * out_row + skip, in_row, grad.data() + o * in_row);
        return std::vector<Tensor>{grad};
      });
}

}  // namespace vqgrasp
