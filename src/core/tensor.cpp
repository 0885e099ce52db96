// Tensor creation, access and the autodiff entry points.
#include "vqgrasp/core/tensor.hpp"

#include <algorithm>
#include <sstream>

#include "layout_twin.hpp"
#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {

std::string shape_string(const Shape& shape) {
  std::ostringstream s;
  s << "[";
  for (std::size_t i = 0; i < shape.size(); ++i) s << (i ? ", " : "") << shape[i];
  s << "]";
  return s.str();
}

std::int64_t shape_numel(const Shape& shape) {
  std::int64_t n = 1;
  for (std::int64_t d : shape) {
    if (d < 0) throw ShapeError("shape " + shape_string(shape) + " has a negative size");
    if (__builtin_mul_overflow(n, d, &n))
      throw ShapeError("shape " + shape_string(shape) + " has more elements than an int64 holds");
  }
  return n;
}

namespace {
Tensor make(const Shape& shape, bool requires_grad) {
  auto impl = std::make_shared<TensorImpl>();
  impl->shape = shape;
  impl->storage = std::make_shared<Storage>(static_cast<std::size_t>(shape_numel(shape)));
  impl->requires_grad = requires_grad;
  return Tensor(std::move(impl));
}
}  // namespace

Tensor Tensor::empty(const Shape& shape) {
  return make(shape, false);
}

Tensor Tensor::zeros(const Shape& shape, bool requires_grad) {
  return full(shape, 0.0f, requires_grad);
}

Tensor Tensor::ones(const Shape& shape, bool requires_grad) {
  return full(shape, 1.0f, requires_grad);
}

Tensor Tensor::full(const Shape& shape, float value, bool requires_grad) {
  Tensor t = make(shape, requires_grad);
  std::fill(t.impl_->storage->begin(), t.impl_->storage->end(), value);
  return t;
}

Tensor Tensor::scalar(float value, bool requires_grad) {
  return full({}, value, requires_grad);
}

Tensor Tensor::from_vector(const Shape& shape, const std::vector<float>& values,
                           bool requires_grad) {
  if (static_cast<std::int64_t>(values.size()) != shape_numel(shape))
    throw ShapeError("Tensor::from_vector: " + std::to_string(values.size()) +
                     " values for shape " + shape_string(shape));
  Tensor t = make(shape, requires_grad);
  std::copy(values.begin(), values.end(), t.data());
  return t;
}

Tensor Tensor::uniform(const Shape& shape, float low, float high, Generator& gen,
                       bool requires_grad) {
  Tensor t = make(shape, requires_grad);
  for (float& v : *t.impl_->storage) v = gen.uniform(low, high);
  return t;
}

Tensor Tensor::normal(const Shape& shape, float mean, float stddev, Generator& gen,
                      bool requires_grad) {
  Tensor t = make(shape, requires_grad);
  for (float& v : *t.impl_->storage) v = static_cast<float>(mean + stddev * gen.normal());
  return t;
}

Tensor Tensor::from_eigen(const Eigen::Ref<const Eigen::MatrixXf>& matrix) {
  Tensor t = make({matrix.rows(), matrix.cols()}, false);
  t.as_matrix() = matrix;
  return t;
}

const TensorImpl& Tensor::checked() const {
  if (!impl_) throw Error("use of an undefined tensor");
  return *impl_;
}

const Shape& Tensor::shape() const {
  return checked().shape;
}

std::int64_t Tensor::size(std::int64_t d) const {
  const std::int64_t n = dim();
  if (d < -n || d >= n)
    throw ShapeError("size(" + std::to_string(d) + ") of a tensor of shape " +
                     shape_string(shape()));
  return shape()[static_cast<std::size_t>(d < 0 ? d + n : d)];
}

float* Tensor::data() {
  layout::materialise(checked());
  return impl_->storage->data();
}
const float* Tensor::data() const {
  layout::materialise(checked());
  return impl_->storage->data();
}

float Tensor::item() const {
  if (numel() != 1)
    throw ShapeError("item() of a tensor of shape " + shape_string(shape()) +
                     " (needs exactly one element)");
  return data()[0];
}

std::vector<float> Tensor::to_vector() const {
  return {data(), data() + numel()};
}

Eigen::Map<RowMatrixXf> Tensor::as_matrix() {
  if (dim() != 2) throw ShapeError("as_matrix() of a tensor of shape " + shape_string(shape()));
  return {data(), size(0), size(1)};
}

Eigen::Map<const RowMatrixXf> Tensor::as_matrix() const {
  if (dim() != 2) throw ShapeError("as_matrix() of a tensor of shape " + shape_string(shape()));
  return {data(), size(0), size(1)};
}

Eigen::MatrixXf Tensor::to_eigen() const {
  return as_matrix();
}

bool Tensor::requires_grad() const {
  return checked().requires_grad;
}

Tensor& Tensor::set_requires_grad(bool requires_grad) {
  if (!is_leaf())
    throw Error("set_requires_grad on a tensor produced by op '" + op_name() +
                "': only leaves can change it (use detach())");
  impl_->requires_grad = requires_grad;
  return *this;
}

bool Tensor::is_leaf() const {
  return checked().grad_fn == nullptr;
}

Tensor Tensor::grad() const {
  return Tensor(checked().grad);
}

void Tensor::zero_grad() {
  checked();
  impl_->grad.reset();
}

void Tensor::backward() const {
  if (numel() != 1)
    throw ShapeError("backward() without a gradient needs a one-element tensor, not shape " +
                     shape_string(shape()) + "; pass the gradient explicitly");
  autograd::run_backward(*this, Tensor::ones(shape()));
}

void Tensor::backward(const Tensor& gradient) const {
  autograd::run_backward(*this, gradient);
}

Tensor Tensor::detach() const {
  auto impl = std::make_shared<TensorImpl>();
  impl->shape = checked().shape;
  impl->storage = impl_->storage;
  return Tensor(std::move(impl));
}

Tensor Tensor::clone() const {
  Tensor t = make(shape(), false);
  std::copy(data(), data() + numel(), t.data());
  return t;
}

std::string Tensor::op_name() const {
  return checked().grad_fn ? impl_->grad_fn->op : std::string();
}

}  // namespace vqgrasp
