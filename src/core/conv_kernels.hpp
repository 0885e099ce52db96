// The convolution kernels behind conv2d and conv_transpose2d, on raw NCHW buffers, each fast
// kernel with a naive reference beside it (the tests check one against the other).
//
// One geometry serves both ops. A conv2d maps an "image" [N, C, H, W] to "columns"
// [N, O, Ho, Wo] with weights [O, C, KH, KW]:
// clang-format off
//   columns[n, o, y, x] = sum_{c,i,j} weight[o, c, i, j] * image[n, c, y*s - p + i*d, x*s - p + j*d]
// clang-format on
// (positions outside the image read 0). conv_transpose2d is the adjoint: its input is the
// columns side and its output the image side, so its forward pass is backward_image, and its
// input gradient is forward.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "vqgrasp/core/conv_engine.hpp"
#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp::kernels {

/// Called first in each kernel's parallel region: Eigen's GEMM inside a task then stays on its
/// thread, whatever team OpenMP gave. In a team of one (one thread asked for, or a call from
/// inside another parallel region) Eigen would otherwise start threads of its own, with a
/// blocking that depends on their count, and so give other bits.
void keep_gemm_on_this_thread();

/// The positions x < columns with 0 <= x * stride + offset < width: [begin, end).
void valid_range(std::int64_t offset, std::int64_t stride, std::int64_t width, std::int64_t columns,
                 std::int64_t& begin, std::int64_t& end);

struct ConvGeometry {
  std::int64_t batch = 1;
  std::int64_t image_channels = 1, image_height = 1, image_width = 1;
  std::int64_t column_channels = 1, column_height = 1, column_width = 1;
  std::int64_t kernel_height = 1, kernel_width = 1;
  std::int64_t stride = 1, padding = 0, dilation = 1;

  std::int64_t patch_size() const { return image_channels * kernel_height * kernel_width; }
  std::int64_t image_size() const { return image_channels * image_height * image_width; }
  std::int64_t column_plane() const { return column_height * column_width; }
  /// Multiply-adds of one pass (forward, or either backward).
  double macs() const {
    return static_cast<double>(batch) * column_channels * column_plane() * patch_size();
  }
};

/// Converted copies of a convolution's activations, kept for the later passes of the same op
/// that read the same buffers: on oneDNN, the output gradient's blocked (in bf16 also rounded)
/// copy serves both backward passes, and in bf16 the copy of the op's input that its forward made
/// serves its weight gradient, so those tensors are converted once per op instead of once per
/// pass (conv.cpp says why the forward's copy is kept in bf16 only). A copy is found by the
/// buffer's address and the layout a pass wants, so the buffers must not change, nor be freed and
/// reused, while the copies live: an op keeps them beside its saved tensors and drops them all
/// once its backward has run. The own kernels read the buffers as they are and keep none.
struct ConvCopies {
  struct Copy;  // the engine's (conv_onednn.cpp)
  std::vector<std::shared_ptr<const Copy>> copies;
};

/// columns = weight * im2col(image) (+ bias[o] when bias is not null): direct_forward or
/// phase_forward where one applies, else im2col_forward.
void forward(const ConvGeometry& g, const float* image, const float* weight, const float* bias,
             float* columns);
/// forward tiled by output rows, the column buffer kept in cache, threads over (image, tile),
/// Eigen's GEMM inside each tile.
void im2col_forward(const ConvGeometry& g, const float* image, const float* weight,
                    const float* bias, float* columns);
/// forward summed tap by tap in vector registers (conv_direct.cpp): for stride 1, at least 8
/// output channels and windows of direct_minimum_taps() or more, and on AVX-512 for undilated
/// windows of 4 taps or more into fewer than 8 channels (GGCNN's 2x2 heads), where it is faster
/// than im2col's.
bool direct_forward_applies(const ConvGeometry& g);
/// 9 taps (3x3 windows) where there are 32 vector registers (AVX-512), 25 where there are 16.
std::int64_t direct_minimum_taps();
void direct_forward(const ConvGeometry& g, const float* image, const float* weight,
                    const float* bias, float* columns);
/// direct_forward's parts, for the phase kernels, whose windows are shifted by a different number
/// of rows and columns in each phase: a stride-1 window (`geometry`'s padding unused) whose first
/// tap for output (0, 0) reads image position (-top, -left), its weights packed for the register
/// tiles.
struct DirectWindow {
  ConvGeometry geometry;
  std::int64_t top = 0, left = 0;
  std::vector<float> packed;
};
DirectWindow make_direct_window(const ConvGeometry& g, std::int64_t top, std::int64_t left,
                                const float* weight);
/// The floats of direct_band's buffer for `rows` output rows.
std::int64_t direct_band_floats(const DirectWindow& w, std::int64_t rows);
/// Output rows [y0, y1) of one image (+ bias[o] when bias is not null) into `out`, row y0 of
/// output channel o at out + o * out_plane; `band` holds direct_band_floats(w, y1 - y0) floats.
void direct_band(const DirectWindow& w, const float* image, const float* bias, std::int64_t y0,
                 std::int64_t y1, float* band, float* out, std::int64_t out_plane);
/// forward of a strided window (dilation 1, at least 8 output channels, 25 taps or more) by its
/// image's phases (conv_phases.cpp): direct_forward of a stride-1 image of stride^2 x C channels.
bool phase_forward_applies(const ConvGeometry& g);
void phase_forward(const ConvGeometry& g, const float* image, const float* weight,
                   const float* bias, float* columns);
/// backward_image of a stride-1 convolution with a square window whose output covers the whole
/// input (the "same" and "valid" layers here), as direct_forward of the output gradient through
/// the flipped, transposed window: for at least 8 image channels and windows of
/// direct_minimum_taps() or more, and for undilated windows of 4 taps or more from fewer than 8
/// column channels.
bool direct_backward_image_applies(const ConvGeometry& g);
void direct_backward_image(const ConvGeometry& g, const float* column_grad, const float* weight,
                           float* image_grad);
/// image_grad = col2im(weight^T * column_grad) (overwritten): phase_direct_backward_image,
/// phase_backward_image or direct_backward_image where one applies (in that order), else
/// im2col_backward_image.
void backward_image(const ConvGeometry& g, const float* column_grad, const float* weight,
                    float* image_grad);
/// backward_image by tiles of output rows: weight^T times the column gradient into a column
/// buffer of every tap, added back onto the image (col2im).
void im2col_backward_image(const ConvGeometry& g, const float* column_grad, const float* weight,
                           float* image_grad);
/// backward_image split by output phase (conv_phases.cpp), for stride > 1, dilation 1 and at
/// least 8 image channels: each
/// of the stride^2 phases of image pixels is one stride-1 product with its own sub-kernel,
/// written straight to its pixels.
bool phase_backward_image_applies(const ConvGeometry& g);
void phase_backward_image(const ConvGeometry& g, const float* column_grad, const float* weight,
                          float* image_grad);
/// The same phases, each summed by the direct kernel (conv_direct.cpp) as a stride-1 convolution
/// of the column gradient with its flipped sub-kernel, shifted by the phase's own rows and
/// columns, into a private band then copied to its pixels: no gathered buffer and no GEMM
/// (taken on AVX-512 only).
bool phase_direct_backward_image_applies(const ConvGeometry& g);
void phase_direct_backward_image(const ConvGeometry& g, const float* column_grad,
                                 const float* weight, float* image_grad);
/// weight_grad = column_grad * im2col(image)^T summed over the batch (overwritten):
/// phase_backward_weight or direct_backward_weight where one applies, else
/// im2col_backward_weight.
void backward_weight(const ConvGeometry& g, const float* image, const float* column_grad,
                     float* weight_grad);
/// backward_weight by tiles of output rows: the column gradient times each tile's column buffer.
void im2col_backward_weight(const ConvGeometry& g, const float* image, const float* column_grad,
                            float* weight_grad);
/// backward_weight summed in vector registers (conv_direct.cpp), for the stride-1 windows where it
/// measured faster than im2col's (the rule's comment says which); direct_add_weight_gradient adds
/// one image's (g.batch 1) and takes any stride-1 geometry with at least one output channel.
bool direct_backward_weight_applies(const ConvGeometry& g);
void direct_backward_weight(const ConvGeometry& g, const float* image, const float* column_grad,
                            float* weight_grad);
void direct_add_weight_gradient(const ConvGeometry& g, const float* image, const float* column_grad,
                                float* weight_grad);
/// backward_weight of a strided window as the direct weight gradient of phase_forward's stride-1
/// convolution (conv_phases.cpp), where the stride divides the window and there are at least 16
/// image channels.
bool phase_backward_weight_applies(const ConvGeometry& g);
void phase_backward_weight(const ConvGeometry& g, const float* image, const float* column_grad,
                           float* weight_grad);

/// sums[c] = the sum of x [batch, channels, plane] over the batch and the plane (a bias's
/// gradient), each plane by Eigen's vectorised sum, the planes in double.
void channel_sums(std::int64_t batch, std::int64_t channels, std::int64_t plane, const float* x,
                  float* sums);

/// x [batch, channels, plane] += bias[c] on each channel c's plane; with `lanes` > 1, x in a layout
/// that blocks channels by that many (layout_twin.hpp; padded lanes left as they are).
void add_channel_bias(std::int64_t batch, std::int64_t channels, std::int64_t plane,
                      std::int64_t lanes, const float* bias, float* x);

/// The same three on oneDNN (conv_onednn.cpp; in builds with VQG_WITH_ONEDNN only), the weight
/// gradient with the bias's (the column gradient's channel sums) when bias_grad is not null, in
/// `precision` (bf16: the inputs rounded to bfloat16, the outputs and sums float32; only where
/// bf16_available()).
/// applies() is false where the image reaches a stride or more beyond the window's last tap,
/// which oneDNN cannot describe (a transposed convolution's output_padding of stride + padding
/// or more, possible where the dilation exceeds the stride).
/// `copies`, where not null, holds the blocked copies of the activations a pass read (its image
/// and column gradient, never its weights) for later passes over the same buffers, which then
/// read them instead of converting again (ConvCopies).
namespace onednn {
bool applies(const ConvGeometry& g);
/// The CPU, as oneDNN sees it, has AVX-512 BF16 (avx512_core_bf16 or later).
bool bf16_available();
void forward(const ConvGeometry& g, const float* image, const float* weight, const float* bias,
             float* columns, ConvPrecision precision = ConvPrecision::fp32,
             ConvCopies* copies = nullptr);
void backward_image(const ConvGeometry& g, const float* column_grad, const float* weight,
                    float* image_grad, ConvPrecision precision = ConvPrecision::fp32,
                    ConvCopies* copies = nullptr);
void backward_weight(const ConvGeometry& g, const float* image, const float* column_grad,
                     float* weight_grad, float* bias_grad,
                     ConvPrecision precision = ConvPrecision::fp32, ConvCopies* copies = nullptr);
/// The same on tensors, for conv2d and conv_transpose2d: an activation input with a twin of
/// this engine's (layout_twin.hpp) is read from it, and the output of forward and
/// backward_image is a new tensor left as the twin of the primitive's layout where that is not
/// the plain one, so a pass that reads it next finds it in the layout it wants.
Tensor forward(const ConvGeometry& g, const Tensor& image, const float* weight, const float* bias,
               ConvPrecision precision, ConvCopies* copies);
/// backward_image, a transposed convolution's forward, adds `bias` (where not null) per image
/// channel.
Tensor backward_image(const ConvGeometry& g, const Tensor& column_grad, const float* weight,
                      const float* bias, ConvPrecision precision, ConvCopies* copies);
void backward_weight(const ConvGeometry& g, const Tensor& image, const Tensor& column_grad,
                     float* weight_grad, float* bias_grad, ConvPrecision precision,
                     ConvCopies* copies);
}  // namespace onednn

/// The same three by direct loops with double accumulation: slow, obviously right.
namespace reference {
void forward(const ConvGeometry& g, const float* image, const float* weight, const float* bias,
             float* columns);
void backward_image(const ConvGeometry& g, const float* column_grad, const float* weight,
                    float* image_grad);
void backward_weight(const ConvGeometry& g, const float* image, const float* column_grad,
                     float* weight_grad);
}  // namespace reference

}  // namespace vqgrasp::kernels
