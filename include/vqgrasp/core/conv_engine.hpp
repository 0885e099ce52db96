// The kernels conv2d and conv_transpose2d run on: the library's own, or oneDNN's (in builds with
// VQG_WITH_ONEDNN, support/config.hpp), and the precision they run in: float32, or bf16 on
// oneDNN where the CPU has AVX-512 BF16 instructions. Both engines compute the same sums, to
// float rounding; bf16 to its own rounding (docs/performance.md).
#pragma once

#include <string>

namespace vqgrasp {

enum class ConvEngine { own, onednn };

/// The engine in use: set_conv_engine's, else VQG_CONV_ENGINE from the environment ("own" or
/// "onednn"), else own. The own kernels are the default because their sums do not depend on the
/// thread count (a run gives the same bits on 1 and 2 threads, ThreadCounts in tests/train);
/// oneDNN's do, and its speed and accuracy on every model's training are still being measured
/// (issue 41, docs/performance.md). On oneDNN in fp32, the layers with fewer than 8 output
/// channels (conv2d's; conv_transpose2d's input channels), such as the grasp heads, and the input
/// gradients into fewer than 8 channels (of a layer reading an image; a transposed convolution's
/// forward to one) still run on the own kernels, which measured faster there.
ConvEngine conv_engine();

/// Sets the engine for the whole process; ValueError for oneDNN in a build without it.
void set_conv_engine(ConvEngine engine);

/// fp32: every pass in float32. bf16 (mixed precision): oneDNN's primitives read the image, the
/// weights and the output gradient rounded to bfloat16 (8 significant bits) and accumulate and
/// write the output, the input and weight gradients and the bias in float32; the tensors, and so
/// the master weights, optimiser state, losses and checkpoints, stay float32. bf16 runs on oneDNN
/// whatever the engine (the own kernels are float32 only), every pass of every layer, the heads
/// included; only a geometry oneDNN cannot describe stays on the own kernels, in float32.
enum class ConvPrecision { fp32, bf16 };

/// "fp32" or "bf16".
std::string to_string(ConvPrecision precision);
/// The inverse of to_string; ValueError naming the text otherwise.
ConvPrecision parse_conv_precision(const std::string& text);

/// Whether bf16 convolutions run here: a build with oneDNN on a CPU with AVX-512 BF16 (oneDNN's
/// avx512_core_bf16 or later, as it detects the CPU; its DNNL_MAX_CPU_ISA lowers it).
bool bf16_available();

/// The precision in use: set_conv_precision's, else VQG_PRECISION from the environment ("fp32"
/// or "bf16", as set_conv_precision takes it), else fp32.
ConvPrecision conv_precision();

/// The precision that asking for `precision` puts in effect: bf16 only where bf16_available();
/// elsewhere fp32, saying so in one line on stderr (once per process), since bf16 without the
/// instructions would be emulated, slower than fp32. Sets nothing.
ConvPrecision usable_conv_precision(ConvPrecision precision);

/// Sets usable_conv_precision(precision) for the whole process and returns it.
ConvPrecision set_conv_precision(ConvPrecision precision);

/// Sets `precision` for its lifetime (set_conv_precision), then restores the one before.
class ConvPrecisionScope {
 public:
  explicit ConvPrecisionScope(ConvPrecision precision);
  ~ConvPrecisionScope();
  ConvPrecisionScope(const ConvPrecisionScope&) = delete;
  ConvPrecisionScope& operator=(const ConvPrecisionScope&) = delete;

 private:
  ConvPrecision before_;
};

}  // namespace vqgrasp
