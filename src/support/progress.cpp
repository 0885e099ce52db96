// Progress line with rate and ETA.
#include "vqgrasp/support/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace vqgrasp {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  long s = std::lround(seconds);
  char buffer[32];
  if (s >= 3600)
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld", s / 60, s % 60);
  return buffer;
}

ProgressLine::ProgressLine(std::string label, std::int64_t total, std::ostream* out)
    : label_(std::move(label)),
      total_(total),
      out_(out != nullptr ? out : &std::cerr),
      terminal_(out == nullptr && isatty(STDERR_FILENO) == 1),
      start_(Clock::now()),
      last_print_(start_) {}

ProgressLine::~ProgressLine() {
  if (!finished_) finish();
}

std::string ProgressLine::format(std::int64_t done, double elapsed,
                                 const std::string& extra) const {
  std::ostringstream s;
  s << label_ << " " << done;
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  if (total_ > 0) s << "/" << total_ << " (" << (100 * done / total_) << "%)";
  char rate_text[32];
  std::snprintf(rate_text, sizeof rate_text, "%.3g", rate);
  s << " " << rate_text << " it/s";
  if (total_ > 0) {
    const double eta = rate > 0 ? (total_ - done) / rate : NAN;
    s << " ETA " << format_duration(eta);
  }
  s << " elapsed " << format_duration(elapsed);
  if (!extra.empty()) s << " " << extra;
  return s.str();
}

void ProgressLine::update(std::int64_t done, const std::string& extra) {
  done_ = done;
  const auto now = Clock::now();
  const double since_print = std::chrono::duration<double>(now - last_print_).count();
  if (since_print < (terminal_ ? 0.2 : 5.0) && done != total_) return;
  last_print_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (terminal_)
    *out_ << "\r\033[K" << format(done, elapsed, extra) << std::flush;
  else
    *out_ << format(done, elapsed, extra) << "\n" << std::flush;
}

void ProgressLine::finish(const std::string& extra) {
  if (finished_) return;
  finished_ = true;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  *out_ << (terminal_ ? "\r\033[K" : "") << format(done_, elapsed, extra) << "\n" << std::flush;
}

}  // namespace vqgrasp
