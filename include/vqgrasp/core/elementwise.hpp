// Elementwise ops with autodiff, meaning what the PyTorch ops of the same names mean. Binary ops
// broadcast with NumPy/PyTorch rules (scalars, per-channel [1, C, 1, 1], any size-1 dimension).
#pragma once

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {

/// The shape two shapes broadcast to; ShapeError naming `op` and both shapes if they do not.
Shape broadcast_shapes(const Shape& a, const Shape& b, const char* op);

Tensor add(const Tensor& a, const Tensor& b);
Tensor sub(const Tensor& a, const Tensor& b);
Tensor mul(const Tensor& a, const Tensor& b);
Tensor div(const Tensor& a, const Tensor& b);

Tensor add(const Tensor& a, float b);
Tensor mul(const Tensor& a, float b);

Tensor neg(const Tensor& x);
Tensor relu(const Tensor& x);
Tensor sigmoid(const Tensor& x);
Tensor tanh(const Tensor& x);
Tensor exp(const Tensor& x);
Tensor log(const Tensor& x);
Tensor square(const Tensor& x);
Tensor pow(const Tensor& x, float exponent);

/// In place, no history: a += b (b broadcast to a's shape). For gradient accumulation and
/// optimisers; throws if a requires grad and grad mode is on.
void add_(Tensor a, const Tensor& b);

inline Tensor operator+(const Tensor& a, const Tensor& b) {
  return add(a, b);
}
inline Tensor operator-(const Tensor& a, const Tensor& b) {
  return sub(a, b);
}
inline Tensor operator*(const Tensor& a, const Tensor& b) {
  return mul(a, b);
}
inline Tensor operator/(const Tensor& a, const Tensor& b) {
  return div(a, b);
}
inline Tensor operator-(const Tensor& x) {
  return neg(x);
}
inline Tensor operator+(const Tensor& a, float b) {
  return add(a, b);
}
inline Tensor operator-(const Tensor& a, float b) {
  return add(a, -b);
}
inline Tensor operator*(const Tensor& a, float b) {
  return mul(a, b);
}
inline Tensor operator*(float a, const Tensor& b) {
  return mul(b, a);
}
inline Tensor operator/(const Tensor& a, float b) {
  return mul(a, 1.0f / b);
}

}  // namespace vqgrasp
