// Running a built tool from a test: its exit status, stdout and stderr.
#pragma once

#include <sys/wait.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace vqgrasp::testing {

struct ToolRun {
  int status = -1;
  std::string out;
  std::string err;
};

/// Runs build/bin/<tool> with `arguments` (already shell-quoted) through the shell.
inline ToolRun run_tool(const std::string& tool, const std::string& arguments) {
  const std::filesystem::path err_file =
      std::filesystem::temp_directory_path() / ("vqg_" + tool + "_stderr.txt");
  const std::string command = std::string(VQG_BINARY_DIR) + "/bin/" + tool + " " + arguments +
                              " 2>'" + err_file.string() + "'";
  ToolRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) run.out.append(buffer, n);
  const int status = pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_file);
  std::stringstream text;
  text << err.rdbuf();
  run.err = text.str();
  return run;
}

}  // namespace vqgrasp::testing
