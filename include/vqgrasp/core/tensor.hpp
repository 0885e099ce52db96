// Tensor: a float32, row-major, contiguous n-d array (NCHW for images, OIHW for conv weights) with
// shared storage, plus what reverse-mode autodiff needs (requires_grad, grad, the op that made it).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "vqgrasp/core/allocator.hpp"

namespace vqgrasp {

using Shape = std::vector<std::int64_t>;
using Storage = std::vector<float, StorageAllocator<float>>;
using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// "[2, 3, 4]".
std::string shape_string(const Shape& shape);
/// Product of the sizes (1 for a 0-d shape). Throws ShapeError on a negative size.
std::int64_t shape_numel(const Shape& shape);

class Generator;
namespace autograd {
struct Node;
}

/// What a Tensor handle points at. Several handles (and detached views) may share `storage`.
struct TensorImpl {
  Shape shape;
  std::shared_ptr<Storage> storage;
  bool requires_grad = false;
  std::shared_ptr<TensorImpl> grad;         ///< accumulated gradient (leaves only)
  std::shared_ptr<autograd::Node> grad_fn;  ///< the op that produced this tensor, if tracked
};

class Tensor {
 public:
  Tensor() = default;  ///< an undefined tensor
  explicit Tensor(std::shared_ptr<TensorImpl> impl) : impl_(std::move(impl)) {}

  // Creation. `requires_grad` makes a leaf whose gradient backward() accumulates.
  static Tensor empty(const Shape& shape);  ///< uninitialised values
  static Tensor zeros(const Shape& shape, bool requires_grad = false);
  static Tensor ones(const Shape& shape, bool requires_grad = false);
  static Tensor full(const Shape& shape, float value, bool requires_grad = false);
  static Tensor scalar(float value, bool requires_grad = false);  ///< a 0-d tensor
  /// Copies `values` (size must equal the shape's element count).
  static Tensor from_vector(const Shape& shape, const std::vector<float>& values,
                            bool requires_grad = false);
  static Tensor uniform(const Shape& shape, float low, float high, Generator& gen,
                        bool requires_grad = false);
  static Tensor normal(const Shape& shape, float mean, float stddev, Generator& gen,
                       bool requires_grad = false);
  /// A 2-d tensor [rows, cols] copied from an Eigen matrix.
  static Tensor from_eigen(const Eigen::Ref<const Eigen::MatrixXf>& matrix);

  bool defined() const { return impl_ != nullptr; }
  const Shape& shape() const;
  std::int64_t dim() const { return static_cast<std::int64_t>(shape().size()); }
  /// Size of dimension d; negative d counts from the end.
  std::int64_t size(std::int64_t d) const;
  std::int64_t numel() const { return shape_numel(shape()); }

  float* data();
  const float* data() const;
  /// The value of a one-element tensor.
  float item() const;
  std::vector<float> to_vector() const;
  /// Copy of a 2-d tensor as an Eigen matrix.
  Eigen::MatrixXf to_eigen() const;
  /// Row-major view of a 2-d tensor's storage (no copy).
  Eigen::Map<RowMatrixXf> as_matrix();
  Eigen::Map<const RowMatrixXf> as_matrix() const;

  // Autodiff.
  bool requires_grad() const;
  /// Only on leaves (tensors no tracked op produced); a frozen parameter has it off.
  Tensor& set_requires_grad(bool requires_grad);
  bool is_leaf() const;
  /// The accumulated gradient; undefined before the first backward.
  Tensor grad() const;
  void zero_grad();
  /// Backpropagates from this one-element tensor (gradient 1).
  void backward() const;
  /// Backpropagates with an explicit gradient of this tensor's shape.
  void backward(const Tensor& gradient) const;
  /// Same storage, no history, no requires_grad.
  Tensor detach() const;
  /// A copy of the values with no history.
  Tensor clone() const;
  /// Name of the op that produced this tensor ("" for a leaf).
  std::string op_name() const;

  const std::shared_ptr<TensorImpl>& impl() const { return impl_; }

 private:
  const TensorImpl& checked() const;
  std::shared_ptr<TensorImpl> impl_;
};

}  // namespace vqgrasp
