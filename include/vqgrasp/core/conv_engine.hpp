// The kernels conv2d and conv_transpose2d run on: the library's own, or oneDNN's (in builds with
// VQG_WITH_ONEDNN, support/config.hpp). Both compute the same sums, to float rounding; the
// choice is for A/B measurement and for the tests.
#pragma once

namespace vqgrasp {

enum class ConvEngine { own, onednn };

/// The engine in use: set_conv_engine's, else VQG_CONV_ENGINE from the environment ("own" or
/// "onednn"), else oneDNN where the build has it (it measured faster on every model's training
/// step, docs/performance.md), else own.
ConvEngine conv_engine();

/// Sets the engine for the whole process; ValueError for oneDNN in a build without it.
void set_conv_engine(ConvEngine engine);

}  // namespace vqgrasp
