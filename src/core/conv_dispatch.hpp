// The convolution passes as conv2d and conv_transpose2d call them, on the engine conv_engine()
// names (conv_engine.hpp): the own kernels' dispatch or oneDNN's primitives. Same geometry and
// roles as conv_kernels.hpp; `copies` (ConvCopies) is used on oneDNN only.
#pragma once

#include "conv_kernels.hpp"

namespace vqgrasp::kernels::dispatch {

void forward(const ConvGeometry& g, const float* image, const float* weight, const float* bias,
             float* columns, ConvCopies* copies = nullptr);
void backward_image(const ConvGeometry& g, const float* column_grad, const float* weight,
                    float* image_grad, ConvCopies* copies = nullptr);
/// The weight gradient into weight_grad and the bias's (the column gradient's channel sums) into
/// bias_grad, each skipped when null.
void backward_weight(const ConvGeometry& g, const float* image, const float* column_grad,
                     float* weight_grad, float* bias_grad, ConvCopies* copies = nullptr);

}  // namespace vqgrasp::kernels::dispatch
