// Tensors whose values an op left in another layout (oneDNN's blocked one) than the plain
// row-major one: the "twin" holds them, and the tensor's storage is written from it only when
// something reads the tensor plain (Tensor::data()). An op that understands the twin's layout
// (a oneDNN convolution, ReLU) reads and writes twins directly, so an activation passed from one
// such op to the next is never converted to the plain layout and back.
//
// A twin belongs to the tensor's storage, so views sharing it (detach, reshape) share the twin.
// It lives until the storage is first read plain, then the plain values are the only ones: a
// tensor never holds both. The state sits in a table beside the tensors, keyed by the storage
// (whose deleter takes its entry out), so a program that makes no twin pays one atomic load per
// data() call.
#pragma once

#include <cstdint>
#include <memory>

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp::layout {

/// A tensor's values in a layout of its maker's, float32. A layout may pad (oneDNN's 16-channel
/// blocks of 8 channels): the padding holds zeros, so an elementwise map over values() is the
/// map over the tensor's values wherever it maps 0 to 0.
class Twin {
 public:
  virtual ~Twin() = default;
  virtual const float* values() const = 0;
  virtual float* values() = 0;
  /// The floats values() holds (the tensor's element count, or more where the layout pads).
  virtual std::int64_t floats() const = 0;
  /// Whether `other` holds its values in the same layout, element for element.
  virtual bool same_layout(const Twin& other) const = 0;
  /// X where the layout is "nChwXc" for a 4-d tensor [N, C, H, W]: the values by image, block of
  /// X channels, row, column and channel in the block (C padded up to a multiple of X), so an op
  /// on each plane of channels runs on each block of them, X lanes at a time; else 0.
  virtual std::int64_t channel_block() const = 0;
  /// A twin of the same layout for a tensor of `shape` (the twin's own, or where channel_block()
  /// is not 0, any 4-d shape), its values not yet written.
  virtual std::shared_ptr<Twin> like(const Shape& shape) const = 0;
  /// Writes the values in the plain layout to `out` (the tensor's element count).
  virtual void write_plain(float* out) const = 0;
};

/// A new tensor of `shape` whose values are those of `twin` (nothing written to its storage yet).
Tensor deferred(const Shape& shape, std::shared_ptr<const Twin> twin);
/// The twin holding t's values, or null where t's storage holds them (plain).
std::shared_ptr<const Twin> twin_of(const Tensor& t);
/// Writes the twin of `impl`'s storage, if it has one, into the storage (sized to the shape's
/// element count) and forgets the twin: Tensor::data() calls this first.
void materialise(const TensorImpl& impl);

}  // namespace vqgrasp::layout
