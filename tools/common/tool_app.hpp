// What every vqgrasp command-line tool shares: --version, --threads, --build-info, the Debug-build
// warning, and turning errors into one line on stderr with exit status 1 (runtime) or 2 (usage).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace vqgrasp::tools {

/// Adds the common options to `app`, parses argv, and runs `body` (which returns the exit code).
/// --help and --version exit 0; a parse error or vqgrasp::UsageError exits 2; any other error
/// prints "NAME: error: MESSAGE" on stderr and exits 1.
int run_tool(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

/// Parses "a,b,c" into numbers (negative values allowed), requiring `count` of them when
/// count > 0. Throws UsageError naming `option` on a bad token.
std::vector<double> parse_number_list(const std::string& text, const std::string& option,
                                      std::size_t count = 0);

}  // namespace vqgrasp::tools
