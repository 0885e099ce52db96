// The number of worker threads vqgrasp uses: VQG_THREADS from the environment, else every core;
// tools override it with --threads. Results do not depend on it beyond float rounding.
#pragma once

namespace vqgrasp {

/// Threads used by parallel kernels (at least 1).
int num_threads();

/// Sets the thread count for the whole process; n <= 0 restores the default (VQG_THREADS or all
/// cores).
void set_num_threads(int n);

}  // namespace vqgrasp
