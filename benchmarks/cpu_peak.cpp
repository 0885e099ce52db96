// The FMA peak: twelve independent accumulators (more than an FMA's latency times its pipes), so
// the loop is bound by the FMA units' throughput alone.
#include "cpu_peak.hpp"

#include <chrono>
#include <fstream>
#include <regex>

namespace vqgrasp::bench {
namespace {
#if defined(__AVX512F__)
constexpr int kLanes = 16;
constexpr const char* kIsa = "AVX-512";
#elif defined(__AVX2__) && defined(__FMA__)
constexpr int kLanes = 8;
constexpr const char* kIsa = "AVX2+FMA";
#elif defined(__AVX__)
constexpr int kLanes = 8;
constexpr const char* kIsa = "AVX";
#else
constexpr int kLanes = 4;
constexpr const char* kIsa = "SSE";
#endif
typedef float Vector __attribute__((vector_size(kLanes * sizeof(float))));
constexpr int kChains = 12;

// FLOP/s of `iterations` rounds of kChains FMAs on vectors. The chains are twelve named values,
// so they stay in registers; the empty asm after each round keeps every step.
double fma_rate(long iterations) {
  const Vector scale = Vector{} + 0.999999f, shift = Vector{} + 1e-7f;
  Vector a0 = Vector{} + 0.f, a1 = Vector{} + 1.f, a2 = Vector{} + 2.f, a3 = Vector{} + 3.f;
  Vector a4 = Vector{} + 4.f, a5 = Vector{} + 5.f, a6 = Vector{} + 6.f, a7 = Vector{} + 7.f;
  Vector a8 = Vector{} + 8.f, a9 = Vector{} + 9.f, a10 = Vector{} + 10.f, a11 = Vector{} + 11.f;
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < iterations; ++i) {
    a0 = a0 * scale + shift;
    a1 = a1 * scale + shift;
    a2 = a2 * scale + shift;
    a3 = a3 * scale + shift;
    a4 = a4 * scale + shift;
    a5 = a5 * scale + shift;
    a6 = a6 * scale + shift;
    a7 = a7 * scale + shift;
    a8 = a8 * scale + shift;
    a9 = a9 * scale + shift;
    a10 = a10 * scale + shift;
    a11 = a11 * scale + shift;
    asm volatile("" : "+v"(a0), "+v"(a1), "+v"(a2), "+v"(a3), "+v"(a4), "+v"(a5));
    asm volatile("" : "+v"(a6), "+v"(a7), "+v"(a8), "+v"(a9), "+v"(a10), "+v"(a11));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Vector sum = a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7 + a8 + a9 + a10 + a11;
  volatile float sink = sum[0];
  (void)sink;
  return 2.0 * kLanes * kChains * static_cast<double>(iterations) / seconds;
}

std::string cpuinfo_field(const std::string& text, const std::string& key) {
  std::smatch m;
  return std::regex_search(text, m, std::regex(key + "\\s*:\\s*([^\\n]*)")) ? m[1].str() : "";
}
}  // namespace

CpuPeak measure_cpu_peak() {
  CpuPeak peak;
  peak.vector_isa = kIsa;
  peak.lanes = kLanes;
  fma_rate(2'000'000);  // warm-up: the clock settles
  double best = 0;
  for (int r = 0; r < 3; ++r) best = std::max(best, fma_rate(5'000'000));
  peak.fma_gflops = best * 1e-9;
  std::ifstream file("/proc/cpuinfo");
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  peak.model = cpuinfo_field(text, "model name");
  const std::string mhz = cpuinfo_field(text, "cpu MHz");
  peak.reported_mhz = mhz.empty() ? 0.0 : std::stod(mhz);
  peak.nominal_gflops = peak.reported_mhz * 1e-3 * kLanes * 2 * 2;
  return peak;
}

}  // namespace vqgrasp::bench
