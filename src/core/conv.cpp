// conv2d and conv_transpose2d: shape checks, the kernel calls, and their backward functions.
#include "vqgrasp/core/conv.hpp"

#include <memory>

#include "conv_dispatch.hpp"
#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/conv_engine.hpp"
#include "vqgrasp/core/op_trace.hpp"
#include "vqgrasp/core/profiler.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
namespace {
using kernels::ConvGeometry;

void check_rank4(const Tensor& t, const char* op, const char* what) {
  if (t.dim() != 4)
    throw ShapeError(std::string(op) + ": " + what + " must be 4-d, got shape " +
                     shape_string(t.shape()));
}

void check_bias(const Tensor& bias, std::int64_t channels, const char* op, const Tensor& weight) {
  if (bias.defined() && bias.shape() != Shape{channels})
    throw ShapeError(std::string(op) + ": bias shape " + shape_string(bias.shape()) +
                     " does not fit weight " + shape_string(weight.shape()) + " (needs [" +
                     std::to_string(channels) + "])");
}

// The batch and the sliding window (kernel, stride, padding, dilation) of either op.
ConvGeometry window_geometry(const Tensor& x, const Tensor& weight, std::int64_t stride,
                             std::int64_t padding, std::int64_t dilation) {
  ConvGeometry g;
  g.batch = x.size(0);
  g.kernel_height = weight.size(2);
  g.kernel_width = weight.size(3);
  g.stride = stride;
  g.padding = padding;
  g.dilation = dilation;
  return g;
}

std::string geometry_text(const Tensor& x, const Tensor& w) {
  return "input " + shape_string(x.shape()) + ", weight " + shape_string(w.shape());
}

// Adds the op to an open op trace: ONNX's Conv or ConvTranspose with the same geometry.
void trace_conv(const char* onnx_type, const Tensor& x, const Tensor& weight, const Tensor& bias,
                const Tensor& out, const ConvGeometry& g, std::int64_t output_padding) {
  if (!op_trace::active()) return;
  using op_trace::Attribute;
  op_trace::Node node{onnx_type, {{x}, {weight}}, out, {}};
  if (bias.defined()) node.inputs.push_back({bias});
  node.attributes = {Attribute::of_ints("kernel_shape", {g.kernel_height, g.kernel_width}),
                     Attribute::of_ints("strides", {g.stride, g.stride}),
                     Attribute::of_ints("pads", {g.padding, g.padding, g.padding, g.padding}),
                     Attribute::of_ints("dilations", {g.dilation, g.dilation})};
  if (output_padding > 0)
    node.attributes.push_back(
        Attribute::of_ints("output_padding", {output_padding, output_padding}));
  op_trace::record(std::move(node));
}

// Where the forward's converted input is worth keeping for the backward (ConvCopies): in bf16,
// where the weight will want a gradient (the pass that reads the input again). In fp32 the copy
// would hold as many bytes as the input until the backward (RGGCNN2's step: 30 % more memory) for
// a step 1-3 % faster (docs/performance.md), so it is made again there.
kernels::ConvCopies* kept_for_backward(const Tensor& weight, kernels::ConvCopies& copies) {
  const bool worth =
      conv_precision() == ConvPrecision::bf16 && autograd::any_requires_grad({weight});
  return worth ? &copies : nullptr;
}

// Records the backward function both ops share: the input's gradient by `input_grad` (a new
// tensor) and the weight's and the bias's by `weight_grad` (the engine's kernels with the op's
// roles of image and columns; a gradient not needed is passed as null), both with the copies the
// forward kept, and the copies dropped once the backward has run (its output gradient's among
// them).
template <typename InputGrad, typename WeightGrad>
Tensor record_conv(const Tensor& out, const char* name, const Tensor& x, const Tensor& weight,
                   const Tensor& bias, const ConvGeometry& g,
                   std::shared_ptr<kernels::ConvCopies> copies, InputGrad input_grad,
                   WeightGrad weight_grad) {
  return autograd::record(
      out, name, {x, weight, bias},
      [g, xd = x.detach(), wd = weight.detach(), copies = std::move(copies), input_grad,
       weight_grad](const Tensor& grad, const auto& need) {
        struct Drop {
          kernels::ConvCopies& copies;
          ~Drop() { copies.copies.clear(); }
        } drop{*copies};
        std::vector<Tensor> grads(3);
        if (need[0]) grads[0] = input_grad(g, grad, wd, copies.get());
        if (need[1]) grads[1] = Tensor::empty(wd.shape());
        if (need[2]) grads[2] = Tensor::empty({grad.size(1)});
        if (need[1] || need[2])
          weight_grad(g, xd, grad, need[1] ? grads[1].data() : nullptr,
                      need[2] ? grads[2].data() : nullptr, copies.get());
        profiler::count_flops(2 * g.macs() * ((need[0] ? 1 : 0) + (need[1] ? 1 : 0)));
        return grads;
      });
}
}  // namespace

Tensor conv2d(const Tensor& x, const Tensor& weight, const Tensor& bias,
              const Conv2dParams& options) {
  profiler::Scope scope("conv2d");
  check_rank4(x, "conv2d", "input");
  check_rank4(weight, "conv2d", "weight");
  if (weight.size(1) != x.size(1))
    throw ShapeError("conv2d: input channels do not match the weight: " + geometry_text(x, weight));
  if (options.stride < 1 || options.dilation < 1 || options.padding < 0)
    throw ValueError("conv2d: stride and dilation must be >= 1 and padding >= 0");
  check_bias(bias, weight.size(0), "conv2d", weight);
  ConvGeometry g = window_geometry(x, weight, options.stride, options.padding, options.dilation);
  g.image_channels = x.size(1);
  g.image_height = x.size(2);
  g.image_width = x.size(3);
  g.column_channels = weight.size(0);
  const std::int64_t span_h = options.dilation * (g.kernel_height - 1) + 1;
  const std::int64_t span_w = options.dilation * (g.kernel_width - 1) + 1;
  g.column_height = (g.image_height + 2 * g.padding - span_h) / g.stride + 1;
  g.column_width = (g.image_width + 2 * g.padding - span_w) / g.stride + 1;
  if (g.image_height + 2 * g.padding < span_h || g.image_width + 2 * g.padding < span_w)
    throw ShapeError("conv2d: kernel larger than the padded input: " + geometry_text(x, weight));
  auto copies = std::make_shared<kernels::ConvCopies>();
  Tensor out = kernels::dispatch::forward(g, x, weight, bias, kept_for_backward(weight, *copies));
  profiler::count_flops(2 * g.macs());
  trace_conv("Conv", x, weight, bias, out, g, 0);
  // conv2d's adjoint: the input gradient is the image side, the weight gradient as usual.
  return record_conv(
      out, "conv2d", x, weight, bias, g, std::move(copies),
      [](const ConvGeometry& geometry, const Tensor& grad, const Tensor& w,
         kernels::ConvCopies* kept) {
        return kernels::dispatch::backward_image(geometry, grad, w, Tensor(), kept);
      },
      kernels::dispatch::backward_weight);
}

Tensor conv_transpose2d(const Tensor& x, const Tensor& weight, const Tensor& bias,
                        const ConvTranspose2dParams& options) {
  profiler::Scope scope("conv_transpose2d");
  check_rank4(x, "conv_transpose2d", "input");
  check_rank4(weight, "conv_transpose2d", "weight");
  if (weight.size(0) != x.size(1))
    throw ShapeError("conv_transpose2d: input channels do not match the weight: " +
                     geometry_text(x, weight));
  if (options.stride < 1 || options.dilation < 1 || options.padding < 0 ||
      options.output_padding < 0)
    throw ValueError("conv_transpose2d: stride and dilation must be >= 1, padding >= 0");
  if (options.output_padding >= options.stride && options.output_padding >= options.dilation)
    throw ValueError("conv_transpose2d: output_padding " + std::to_string(options.output_padding) +
                     " must be smaller than stride or dilation");
  check_bias(bias, weight.size(1), "conv_transpose2d", weight);
  ConvGeometry g = window_geometry(x, weight, options.stride, options.padding, options.dilation);
  g.column_channels = x.size(1);
  g.column_height = x.size(2);
  g.column_width = x.size(3);
  g.image_channels = weight.size(1);
  g.image_height = (g.column_height - 1) * g.stride - 2 * g.padding +
                   g.dilation * (g.kernel_height - 1) + options.output_padding + 1;
  g.image_width = (g.column_width - 1) * g.stride - 2 * g.padding +
                  g.dilation * (g.kernel_width - 1) + options.output_padding + 1;
  if (g.image_height < 1 || g.image_width < 1)
    throw ShapeError("conv_transpose2d: empty output for " + geometry_text(x, weight));
  auto copies = std::make_shared<kernels::ConvCopies>();
  Tensor out =
      kernels::dispatch::backward_image(g, x, weight, bias, kept_for_backward(weight, *copies));
  profiler::count_flops(2 * g.macs());
  trace_conv("ConvTranspose", x, weight, bias, out, g, options.output_padding);
  // The roles swapped: x is the columns side, so its gradient is conv2d's forward of the output
  // gradient, the weight gradient takes the output gradient as the image, and the bias sums the
  // output gradient, the image side.
  return record_conv(
      out, "conv_transpose2d", x, weight, bias, g, std::move(copies),
      [](const ConvGeometry& geometry, const Tensor& grad, const Tensor& w,
         kernels::ConvCopies* kept) {
        return kernels::dispatch::forward(geometry, grad, w, Tensor(), kept);
      },
      [](const ConvGeometry& geometry, const Tensor& columns, const Tensor& grad, float* w_grad,
         float* b_grad, kernels::ConvCopies* kept) {
        if (w_grad != nullptr)
          kernels::dispatch::backward_weight(geometry, grad, columns, w_grad, nullptr, kept);
        if (b_grad != nullptr)
          kernels::channel_sums(geometry.batch, geometry.image_channels,
                                geometry.image_height * geometry.image_width, grad.data(), b_grad);
      });
}

}  // namespace vqgrasp
