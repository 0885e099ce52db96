// The choice of convolution engine (conv_engine, set_conv_engine, VQG_CONV_ENGINE) and precision
// (conv_precision, set_conv_precision, VQG_PRECISION), and the dispatch of each pass to them.
#include "conv_dispatch.hpp"

#include <atomic>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>

#include "vqgrasp/core/conv_engine.hpp"
#include "vqgrasp/support/config.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
namespace {
void check_available(ConvEngine engine, const std::string& where) {
  if (engine == ConvEngine::onednn && !VQG_WITH_ONEDNN)
    throw ValueError(where + ": this build of vqgrasp has no oneDNN (configure with " +
                     "-DVQG_WITH_ONEDNN=ON)");
}

ConvEngine default_engine() {
  const char* env = std::getenv("VQG_CONV_ENGINE");
  if (env == nullptr || *env == '\0') return ConvEngine::own;
  const std::string name = env;
  if (name != "own" && name != "onednn")
    throw ValueError("VQG_CONV_ENGINE='" + name + "' is not a convolution engine (own or onednn)");
  const ConvEngine engine = name == "own" ? ConvEngine::own : ConvEngine::onednn;
  check_available(engine, "VQG_CONV_ENGINE=onednn");
  return engine;
}

std::atomic<ConvEngine>& current() {
  static std::atomic<ConvEngine> engine{default_engine()};
  return engine;
}

ConvPrecision default_precision() {
  const char* env = std::getenv("VQG_PRECISION");
  if (env == nullptr || *env == '\0') return ConvPrecision::fp32;
  try {
    return usable_conv_precision(parse_conv_precision(env));
  } catch (const ValueError& e) {
    throw ValueError(std::string("VQG_PRECISION: ") + e.what());
  }
}

std::atomic<ConvPrecision>& current_precision() {
  static std::atomic<ConvPrecision> precision{default_precision()};
  return precision;
}

// The precision oneDNN runs a pass on `g` in, or nothing where the own kernels run it. In fp32
// the own kernels run the layers with fewer than 8 channels on the columns side (the grasp heads:
// GGCNN2's 1x1 16 -> 4 at 300 px, GGCNN's 2x2 32 -> 4 at 301), whose passes oneDNN ran at
// 0.46-0.66 of their speed, and the input gradients into fewer than 8 image channels (the
// cascades' first grasp layer, 11x11 to 3 channels, at 0.46; the decoders' transposed forward to
// 3): oneDNN pads such channels to its 16-channel blocks. In bf16 every pass runs on oneDNN: there
// the heads read their input's twin as it is, and the steps measured faster so
// (docs/performance.md).
[[maybe_unused]] std::optional<ConvPrecision> on_onednn(const kernels::ConvGeometry& g,
                                                        bool image_gradient) {
#if VQG_WITH_ONEDNN
  if (!kernels::onednn::applies(g)) return std::nullopt;
  const ConvPrecision precision = current_precision().load(std::memory_order_relaxed);
  if (precision == ConvPrecision::bf16) return precision;
  const bool few = g.column_channels < 8 || (image_gradient && g.image_channels < 8);
  if (current().load(std::memory_order_relaxed) == ConvEngine::onednn && !few) return precision;
#else
  (void)g;
  (void)image_gradient;
#endif
  return std::nullopt;
}
}  // namespace

ConvEngine conv_engine() {
  return current().load();
}

void set_conv_engine(ConvEngine engine) {
  check_available(engine, "set_conv_engine(onednn)");
  current().store(engine);
}

std::string to_string(ConvPrecision precision) {
  return precision == ConvPrecision::bf16 ? "bf16" : "fp32";
}

ConvPrecision parse_conv_precision(const std::string& text) {
  if (text == "fp32") return ConvPrecision::fp32;
  if (text == "bf16") return ConvPrecision::bf16;
  throw ValueError("'" + text + "' is not a precision (fp32 or bf16)");
}

bool bf16_available() {
#if VQG_WITH_ONEDNN
  return kernels::onednn::bf16_available();
#else
  return false;
#endif
}

ConvPrecision usable_conv_precision(ConvPrecision precision) {
  if (precision == ConvPrecision::fp32 || bf16_available()) return precision;
  static std::once_flag said;
  std::call_once(said, [] {
    std::cerr << "vqgrasp: bf16 asked for, but "
              << (VQG_WITH_ONEDNN ? "this CPU has no AVX-512 BF16 instructions"
                                  : "this build of vqgrasp has no oneDNN")
              << ": the convolutions run in fp32\n";
  });
  return ConvPrecision::fp32;
}

ConvPrecision conv_precision() {
  return current_precision().load();
}

ConvPrecision set_conv_precision(ConvPrecision precision) {
  const ConvPrecision used = usable_conv_precision(precision);
  current_precision().store(used);
  return used;
}

ConvPrecisionScope::ConvPrecisionScope(ConvPrecision precision) : before_(conv_precision()) {
  set_conv_precision(precision);
}

ConvPrecisionScope::~ConvPrecisionScope() {
  current_precision().store(before_);
}

namespace kernels::dispatch {
Tensor forward(const ConvGeometry& g, const Tensor& image, const Tensor& weight, const Tensor& bias,
               [[maybe_unused]] ConvCopies* copies) {
  const float* b = bias.defined() ? bias.data() : nullptr;
#if VQG_WITH_ONEDNN
  if (const auto precision = on_onednn(g, false))
    return onednn::forward(g, image, weight.data(), b, *precision, copies);
#endif
  Tensor columns = Tensor::empty({g.batch, g.column_channels, g.column_height, g.column_width});
  kernels::forward(g, image.data(), weight.data(), b, columns.data());
  return columns;
}

Tensor backward_image(const ConvGeometry& g, const Tensor& column_grad, const Tensor& weight,
                      const Tensor& bias, [[maybe_unused]] ConvCopies* copies) {
  const float* b = bias.defined() ? bias.data() : nullptr;
#if VQG_WITH_ONEDNN
  if (const auto precision = on_onednn(g, true))
    return onednn::backward_image(g, column_grad, weight.data(), b, *precision, copies);
#endif
  Tensor image_grad = Tensor::empty({g.batch, g.image_channels, g.image_height, g.image_width});
  kernels::backward_image(g, column_grad.data(), weight.data(), image_grad.data());
  if (b != nullptr)
    add_channel_bias(g.batch, g.image_channels, g.image_height * g.image_width, 1, b,
                     image_grad.data());
  return image_grad;
}

void backward_weight(const ConvGeometry& g, const Tensor& image, const Tensor& column_grad,
                     float* weight_grad, float* bias_grad, [[maybe_unused]] ConvCopies* copies) {
#if VQG_WITH_ONEDNN
  const auto precision = on_onednn(g, false);
  if (precision && weight_grad != nullptr)
    return onednn::backward_weight(g, image, column_grad, weight_grad, bias_grad, *precision,
                                   copies);
#endif
  if (weight_grad != nullptr)
    kernels::backward_weight(g, image.data(), column_grad.data(), weight_grad);
  if (bias_grad != nullptr)
    channel_sums(g.batch, g.column_channels, g.column_plane(), column_grad.data(), bias_grad);
}
}  // namespace kernels::dispatch
}  // namespace vqgrasp
