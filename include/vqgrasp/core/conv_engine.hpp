// The kernels conv2d and conv_transpose2d run on: the library's own, or oneDNN's (in builds with
// VQG_WITH_ONEDNN, support/config.hpp). Both compute the same sums, to float rounding; the
// choice is for A/B measurement and for the tests.
#pragma once

namespace vqgrasp {

enum class ConvEngine { own, onednn };

/// The engine in use: set_conv_engine's, else VQG_CONV_ENGINE from the environment ("own" or
/// "onednn"), else own. The own kernels are the default because their sums do not depend on the
/// thread count (a run gives the same bits on 1 and 2 threads, ThreadCounts in tests/train);
/// oneDNN's do, and its speed and accuracy on every model's training are still being measured
/// (issue 41, docs/performance.md).
ConvEngine conv_engine();

/// Sets the engine for the whole process; ValueError for oneDNN in a build without it.
void set_conv_engine(ConvEngine engine);

}  // namespace vqgrasp
