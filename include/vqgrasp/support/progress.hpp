// A progress line for long-running work: "label 120/400 (30%) 8.1 it/s ETA 0:34 extra", redrawn in
// place on a terminal and printed at most every few seconds otherwise (logs stay readable).
#pragma once

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <string>

namespace vqgrasp {

class ProgressLine {
 public:
  /// total <= 0 means unknown (no percentage or ETA). Writes to `out` (stderr by default).
  ProgressLine(std::string label, std::int64_t total, std::ostream* out = nullptr);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// Reports `done` items finished; `extra` is appended (a loss value, say).
  void update(std::int64_t done, const std::string& extra = "");
  /// Prints the final line with a newline; called by the destructor when not called before.
  void finish(const std::string& extra = "");

  /// "label done/total (p%) rate unit/s ETA m:ss extra", as the line shows it.
  std::string format(std::int64_t done, double elapsed_seconds, const std::string& extra) const;

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  std::int64_t total_;
  std::ostream* out_;
  bool terminal_;
  bool finished_ = false;
  std::int64_t done_ = 0;
  Clock::time_point start_;
  Clock::time_point last_print_;
};

/// "1:05:09" or "4:07" from seconds.
std::string format_duration(double seconds);

}  // namespace vqgrasp
