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
thread_local const char* t_part = nullptr;
thread_local bool t_part_backward = false;
std::map<std::string, OpStats>& stats() {
  static std::map<std::string, OpStats> table;
  return table;
}
std::map<std::string, OpStats>& part_stats() {
  static std::map<std::string, OpStats> table;
  return table;
}
bool g_parts_named = false;  // guarded by g_mutex: an op ran inside some Part

void add(std::map<std::string, OpStats>& table, const std::string& name, double ms, double flops) {
  OpStats& s = table[name];
  s.name = name;
  ++s.calls;
  s.total_ms += ms;
  s.flops += flops;
}

std::vector<OpStats> sorted(const std::map<std::string, OpStats>& table) {
  std::vector<OpStats> out;
  for (const auto& [name, s] : table) out.push_back(s);
  std::sort(out.begin(), out.end(),
            [](const OpStats& a, const OpStats& b) { return a.total_ms > b.total_ms; });
  return out;
}

std::string format(const std::vector<OpStats>& rows, const char* first_column) {
  double total = 0.0;
  for (const OpStats& s : rows) total += s.total_ms;
  std::string text;
  char line[160];
  std::snprintf(line, sizeof line, "%-32s %8s %12s %10s %7s %9s\n", first_column, "calls",
                "total ms", "mean ms", "share", "GFLOP/s");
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
  part_stats().clear();
  g_parts_named = false;
}

Part::Part(const char* name, bool backward)
    : previous_(t_part), previous_backward_(t_part_backward) {
  t_part = name;
  t_part_backward = backward;
}

Part::~Part() {
  t_part = previous_;
  t_part_backward = previous_backward_;
}

const char* current_part() {
  return t_part;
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
  add(stats(), name_, ms, flops_);
  g_parts_named = g_parts_named || t_part != nullptr;
  add(part_stats(),
      std::string(t_part != nullptr ? t_part : "rest") + (t_part_backward ? " backward" : ""), ms,
      flops_);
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
  return sorted(stats());
}

std::vector<OpStats> part_snapshot() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return g_parts_named ? sorted(part_stats()) : std::vector<OpStats>();
}

std::string parts_table() {
  return format(part_snapshot(), "part");
}

std::string table() {
  return format(snapshot(), "op");
}

}  // namespace vqgrasp::profiler
