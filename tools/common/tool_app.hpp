// What every vqgrasp command-line tool shares: --version, --threads, --build-info, the Debug-build
// warning, and turning errors into one line on stderr with exit status 1 (runtime) or 2 (usage).
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>

namespace vqgrasp::tools {

/// Adds the common options to `app`, parses argv, and runs `body` (which returns the exit code).
/// --help and --version exit 0; a parse error, NaN or infinity given to a number flag, or
/// vqgrasp::UsageError exits 2; any other error prints "NAME: error: MESSAGE" on stderr and exits
/// 1 (a filesystem error as "PATH: what failed").
int run_tool(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

/// Guards the output folder of a tool: when the tool fails (this is destroyed while an exception
/// unwinds), the folders it created on the way to `dir` are removed again if they hold no file, so
/// a failed run leaves no empty folder behind (a run that wrote a file keeps it, e.g. to resume).
class NewOutputFolder {
 public:
  explicit NewOutputFolder(const std::filesystem::path& dir);
  ~NewOutputFolder();
  NewOutputFolder(const NewOutputFolder&) = delete;
  NewOutputFolder& operator=(const NewOutputFolder&) = delete;

 private:
  std::filesystem::path created_;  // the outermost folder that did not exist; empty: none
  int unwinding_ = 0;              // std::uncaught_exceptions() at construction
};

/// A count flag's check: an integer from `low` up (CLI::PositiveNumber would name its bound as a
/// 309-digit number).
inline CLI::Range at_least(int low) {
  return CLI::Range(low, 1 << 30);
}

/// Adds --precision (fp32 or bf16: the number format of the convolutions' inputs,
/// vqgrasp::ConvPrecision; default VQG_PRECISION's, else fp32), its text into `text`.
CLI::Option* add_precision_option(CLI::App& app, std::string& text);

/// Parses "a,b,c" into finite numbers (negative values allowed), requiring `count` of them when
/// count > 0. Throws UsageError naming `option` on a bad token, NaN or infinity.
std::vector<double> parse_number_list(const std::string& text, const std::string& option,
                                      std::size_t count = 0);

}  // namespace vqgrasp::tools
