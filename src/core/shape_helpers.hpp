// Private helpers of the core for shapes: dim normalisation, contiguous strides, and walking an
// output shape while tracking the offsets of inputs that broadcast to it.
#pragma once

#include <cstdint>
#include <vector>

#include <string>

#include "vqgrasp/core/tensor.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::detail {

/// d in [-rank, rank) mapped to [0, rank); ShapeError naming `op` otherwise.
inline std::int64_t normalise_dim(std::int64_t d, std::int64_t rank, const char* op,
                                  const Shape& shape) {
  if (d < -rank || d >= rank)
    throw ShapeError(std::string(op) + ": dim " + std::to_string(d) + " out of range for shape " +
                     shape_string(shape));
  return d < 0 ? d + rank : d;
}

/// A contiguous tensor of `shape` seen around dim d (normalised): outer_size blocks (the product
/// of the sizes before d), each of shape[d] rows of inner_size elements (those after d).
inline std::int64_t outer_size(const Shape& shape, std::int64_t d) {
  std::int64_t n = 1;
  for (std::int64_t k = 0; k < d; ++k) n *= shape[static_cast<std::size_t>(k)];
  return n;
}
inline std::int64_t inner_size(const Shape& shape, std::int64_t d) {
  std::int64_t n = 1;
  for (std::size_t k = static_cast<std::size_t>(d) + 1; k < shape.size(); ++k) n *= shape[k];
  return n;
}

/// Element strides of a contiguous tensor of `shape`.
inline std::vector<std::int64_t> contiguous_strides(const Shape& shape) {
  std::vector<std::int64_t> strides(shape.size(), 1);
  for (std::size_t k = shape.size(); k-- > 1;) strides[k - 1] = strides[k] * shape[k];
  return strides;
}

/// Element strides of a contiguous tensor of shape `in`, aligned to the trailing dims of `out`,
/// with 0 where `in` has size 1 (or lacks the dim) and `out` does not.
inline std::vector<std::int64_t> broadcast_strides(const Shape& in, const Shape& out) {
  std::vector<std::int64_t> strides(out.size(), 0);
  std::int64_t stride = 1;
  for (std::size_t k = 0; k < in.size(); ++k) {
    const std::size_t i = in.size() - 1 - k;
    const std::size_t o = out.size() - 1 - k;
    strides[o] = in[i] == 1 ? 0 : stride;
    stride *= in[i];
  }
  return strides;
}

/// Calls f(out_offset, a_offset, b_offset) for every element of `out`, in row-major order.
template <typename F>
void for_each_broadcast(const Shape& out, const std::vector<std::int64_t>& sa,
                        const std::vector<std::int64_t>& sb, F&& f) {
  const std::int64_t total = shape_numel(out);
  if (total == 0) return;
  if (out.empty()) {
    f(0, 0, 0);
    return;
  }
  const std::size_t rank = out.size();
  const std::int64_t inner = out[rank - 1];
  const std::int64_t ia = sa[rank - 1], ib = sb[rank - 1];
  std::vector<std::int64_t> index(rank, 0);
  std::int64_t a = 0, b = 0;
  for (std::int64_t o = 0; o < total; o += inner) {
    for (std::int64_t j = 0; j < inner; ++j) f(o + j, a + j * ia, b + j * ib);
    for (std::size_t d = rank - 1; d-- > 0;) {
      ++index[d];
      a += sa[d];
      b += sb[d];
      if (index[d] < out[d]) break;
      a -= sa[d] * out[d];
      b -= sb[d] * out[d];
      index[d] = 0;
    }
  }
}

}  // namespace vqgrasp::detail
