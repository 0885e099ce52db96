// The choice of convolution engine (conv_engine, set_conv_engine, VQG_CONV_ENGINE) and the
// dispatch of each pass to it.
#include "conv_dispatch.hpp"

#include <atomic>
#include <cstdlib>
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

[[maybe_unused]] bool on_onednn(const kernels::ConvGeometry& g) {
#if VQG_WITH_ONEDNN
  return current().load(std::memory_order_relaxed) == ConvEngine::onednn &&
         kernels::onednn::applies(g);
#else
  (void)g;
  return false;
#endif
}
}  // namespace

ConvEngine conv_engine() {
  return current().load();
}

void set_conv_engine(ConvEngine engine) {
  check_available(engine, "set_conv_engine(onednn)");
  current().store(engine);
}

namespace kernels::dispatch {
void forward(const ConvGeometry& g, const float* image, const float* weight, const float* bias,
             float* columns) {
#if VQG_WITH_ONEDNN
  if (on_onednn(g)) return onednn::forward(g, image, weight, bias, columns);
#endif
  kernels::forward(g, image, weight, bias, columns);
}

void backward_image(const ConvGeometry& g, const float* column_grad, const float* weight,
                    float* image_grad) {
#if VQG_WITH_ONEDNN
  if (on_onednn(g)) return onednn::backward_image(g, column_grad, weight, image_grad);
#endif
  kernels::backward_image(g, column_grad, weight, image_grad);
}

void backward_weight(const ConvGeometry& g, const float* image, const float* column_grad,
                     float* weight_grad, float* bias_grad) {
#if VQG_WITH_ONEDNN
  if (on_onednn(g) && weight_grad != nullptr)
    return onednn::backward_weight(g, image, column_grad, weight_grad, bias_grad);
#endif
  if (weight_grad != nullptr) kernels::backward_weight(g, image, column_grad, weight_grad);
  if (bias_grad != nullptr)
    channel_sums(g.batch, g.column_channels, g.column_plane(), column_grad, bias_grad);
}
}  // namespace kernels::dispatch
}  // namespace vqgrasp
