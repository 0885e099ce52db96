// Running a command from a test and collecting its exit status, stdout and stderr: shared by the
// tests that run the built tools.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "support/scratch_folder.hpp"

namespace vqgrasp::testing {

struct ToolRun {
  int status = -1;  ///< the exit status, -1 when the command did not exit normally
  std::string out;
  std::string err;
};

/// Runs `command` (a shell command line, arguments already quoted) and waits for it.
inline ToolRun run_command(const std::string& command) {
  const std::string err_path = (process_scratch_folder() / "tool_stderr.txt").string();
  ToolRun run;
  FILE* pipe = popen((command + " 2>'" + err_path + "'").c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) run.out.append(buffer, n);
  const int status = pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_path);
  std::stringstream text;
  text << err.rdbuf();
  run.err = text.str();
  return run;
}

}  // namespace vqgrasp::testing
