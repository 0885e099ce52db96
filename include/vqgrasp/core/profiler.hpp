// A per-op time profile, like PyTorch's profiler table: while enabled, every op's forward call and
// every backward function is timed under the op's name; table() prints calls, total and mean
// time and share, heaviest first. Only the outermost timed scope of a thread counts, so an op
// built from other ops (or a backward that calls ops) is not counted twice. Off by default; when
// off an op pays one flag check. Ops that do matrix work (convolutions, matmul) also count their
// floating-point operations, so the table shows GFLOP/s and a benchmark can count a model's work.
// A model may also name the parts of its forward pass (Part); each op's time then counts to its
// part as well, and each backward to "<part> backward" (a node keeps the part it was recorded
// in), so parts_table() shows where a training step goes by part of the network.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace vqgrasp::profiler {

struct OpStats {
  std::string name;  ///< "conv2d", "conv2d backward", ...
  std::int64_t calls = 0;
  double total_ms = 0.0;
  double flops = 0.0;  ///< floating-point operations counted inside this op's calls
};

void enable(bool on = true);
bool enabled();
void reset();
/// Stats sorted by total time, largest first.
std::vector<OpStats> snapshot();
/// A text table: op, calls, total ms, mean ms, % of the profiled total.
std::string table();

/// Adds `flops` to the outermost open Scope of this thread (nothing when profiling is off).
void count_flops(double flops);
/// Sum of the flops of every op in the profile.
double total_flops();

/// The ops run (and the nodes recorded) in this thread during its lifetime belong to the part
/// `name` (a string that outlives the profile, such as a literal); parts nest, the innermost
/// counting. Backward runs each node's gradient inside a Part of the node's part, as a backward.
class Part {
 public:
  explicit Part(const char* name, bool backward = false);
  ~Part();
  Part(const Part&) = delete;
  Part& operator=(const Part&) = delete;

 private:
  const char* previous_;
  bool previous_backward_;
};

/// This thread's innermost part, or nullptr outside every Part.
const char* current_part();

/// Time and floating-point operations per part ("<part>" and "<part> backward"; ops outside
/// every part under "rest"), sorted by total time, largest first; empty when no op ran in a part.
std::vector<OpStats> part_snapshot();
/// part_snapshot as a text table like table()'s.
std::string parts_table();

/// Times its lifetime under `name` when profiling is enabled and no other Scope of this thread
/// is open.
class Scope {
 public:
  explicit Scope(const char* name);
  explicit Scope(const std::string& name) : Scope(name.c_str()) {}
  ~Scope();
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;

 private:
  bool nested_ = false;  ///< counted in this thread's depth
  bool active_ = false;  ///< the outermost scope: records its time
  std::string name_;
  double flops_ = 0.0;
  std::chrono::steady_clock::time_point start_;
  friend void count_flops(double);
};

}  // namespace vqgrasp::profiler
