// The machine's float32 peak for the benchmarks' "of peak" figures: measured, by chains of fused
// multiply-adds on the widest vectors the build targets (independent of any kernel of the
// library), and nominal, from what /proc/cpuinfo reports (its clock may be a virtual machine's
// base clock, below what the core runs at, so the measured peak is the one the shares use).
#pragma once

#include <string>

namespace vqgrasp::bench {

struct CpuPeak {
  std::string model;          ///< /proc/cpuinfo "model name" ("" if absent)
  double reported_mhz = 0.0;  ///< its "cpu MHz" (0 if absent)
  std::string vector_isa;     ///< what the build's vectors are: "AVX-512", "AVX2+FMA", ...
  int lanes = 1;              ///< floats per vector of the build
  double fma_gflops = 0.0;    ///< measured on one thread
  /// reported_mhz x lanes x 2 (an FMA is two FLOPs) x 2 (two FMA pipes, as on the project's
  /// AVX2 and AVX-512 machines); 0 when the clock is not reported.
  double nominal_gflops = 0.0;
};

/// Measures one thread's FMA rate (about 0.2 s) and reads /proc/cpuinfo.
CpuPeak measure_cpu_peak();

}  // namespace vqgrasp::bench
