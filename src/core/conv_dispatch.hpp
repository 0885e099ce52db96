// The convolution passes as conv2d and conv_transpose2d call them, on the engine conv_engine()
// names (conv_engine.hpp): the own kernels' dispatch or oneDNN's primitives. Same geometry and
// roles as conv_kernels.hpp, on tensors: on oneDNN an activation may come and go as a twin in
// oneDNN's layout (layout_twin.hpp), which the own kernels read plain. `copies` (ConvCopies) is
// used on oneDNN only.
#pragma once

#include "conv_kernels.hpp"

namespace vqgrasp::kernels::dispatch {

/// The columns of `image` (+ bias where defined), a new tensor.
Tensor forward(const ConvGeometry& g, const Tensor& image, const Tensor& weight, const Tensor& bias,
               ConvCopies* copies = nullptr);
/// The image gradient of `column_grad` (+ bias per image channel where defined: a transposed
/// convolution's forward), a new tensor.
Tensor backward_image(const ConvGeometry& g, const Tensor& column_grad, const Tensor& weight,
                      const Tensor& bias, ConvCopies* copies = nullptr);
/// The weight gradient into weight_grad and the bias's (the column gradient's channel sums) into
/// bias_grad, each skipped when null.
void backward_weight(const ConvGeometry& g, const Tensor& image, const Tensor& column_grad,
                     float* weight_grad, float* bias_grad, ConvCopies* copies = nullptr);

}  // namespace vqgrasp::kernels::dispatch
