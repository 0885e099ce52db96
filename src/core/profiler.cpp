// Storage and printing of the per-op profile.
#include "vqgrasp/core/profiler.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <map>
#include <mutex>

namespace vqgrasp::profiler {
namespace {
std::atomic<bool> g_enabled{false};
std::mutex g_mutex;
thread_local int t_depth = 0;
thread_local Scope* t_active = nullptr;
std::map<std::string, OpStats>& stats() {
  static std::map<std::string, OpStats> table;
  return table;
}
}  // namespace

void enable(bool on) {
  g_enabled = on;
}
bool enabled() {
  return g_enabled.load(std::memory_order_relaxed);
}

void reset() {
  std::lock_guard<std::mutex> lock(g_mutex);
  stats().clear();
}

Scope::Scope(const char* name) {
  if (!enabled()) return;
  nested_ = true;
  if (t_depth++ > 0) return;
  active_ = true;
  t_active = this;
  name_ = name;
  start_ = std::chrono::steady_clock::now();
}

Scope::~Scope() {
  if (nested_) --t_depth;
  if (!active_) return;
  t_active = nullptr;
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  std::lock_guard<std::mutex> lock(g_mutex);
  OpStats& s = stats()[name_];
  s.name = name_;
  ++s.calls;
  s.total_ms += ms;
  s.flops += flops_;
}

void count_flops(double flops) {
  if (t_active != nullptr) t_active->flops_ += flops;
}

double total_flops() {
  double total = 0.0;
  for (const OpStats& s : snapshot()) total += s.flops;
  return total;
}

std::vector<OpStats> snapshot() {
  std::lock_guard<std::mutex> lock(g_mutex);
  std::vector<OpStats> out;
  for (const auto& [name, s] : stats()) out.push_back(s);
  std::sort(out.begin(), out.end(),
            [](const OpStats& a, const OpStats& b) { return a.total_ms > b.total_ms; });
  return out;
}

std::string table() {
  const std::vector<OpStats> rows = snapshot();
  double total = 0.0;
  for (const OpStats& s : rows) total += s.total_ms;
  std::string text;
  char line[160];
  std::snprintf(line, sizeof line, "%-32s %8s %12s %10s %7s %9s\n", "op", "calls", "total ms",
                "mean ms", "share", "GFLOP/s");
  text += line;
  for (const OpStats& s : rows) {
    char rate[16] = "";
    if (s.flops > 0 && s.total_ms > 0)
      std::snprintf(rate, sizeof rate, "%.1f", s.flops / (s.total_ms * 1e6));
    std::snprintf(line, sizeof line, "%-32s %8lld %12.2f %10.3f %6.1f%% %9s\n", s.name.c_str(),
                  static_cast<long long>(s.calls), s.total_ms, s.total_ms / s.calls,
                  total > 0 ? 100.0 * s.total_ms / total : 0.0, rate);
    text += line;
  }
  std::snprintf(line, sizeof line, "%-32s %8s %12.2f\n", "total", "", total);
  text += line;
  return text;
}

}  // namespace vqgrasp::profiler
