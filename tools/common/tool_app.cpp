// Shared start-up and error handling of the command-line tools.
#include "tool_app.hpp"

#include <csignal>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "vqgrasp/support/build_info.hpp"
#include "vqgrasp/support/communicator.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/threads.hpp"
#include "vqgrasp/support/version.hpp"

namespace vqgrasp::tools {

namespace {
// " (rank r of n)" in an mpirun launch of several ranks, else nothing.
std::string rank_label() {
  const Communicator& world = Communicator::world();
  if (world.size() == 1) return "";
  return " (rank " + std::to_string(world.rank()) + " of " + std::to_string(world.size()) + ")";
}

// A rank of an mpirun launch that fails ends the launch: the others would wait for it forever.
int failed(int exit_code) {
  if (Communicator::world().size() > 1) {
    std::cerr.flush();
    Communicator::world().abort(exit_code);
  }
  return exit_code;
}
}  // namespace

int run_tool(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  int threads = 0;
  bool show_build = false;
  app.set_version_flag("--version", std::string(app.get_name()) + " (vqgrasp) " + kVersion);
  app.add_option("--threads", threads, "worker threads (default: VQG_THREADS or all cores)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--build-info", show_build, "print the build configuration and exit");
  const std::string name = app.get_name();
  // A file size limit (ulimit -f) would otherwise kill the tool by SIGXFSZ in the middle of a
  // write; ignored, the write fails with EFBIG and the tool reports it like a full disk.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    Communicator::world();  // every rank of an mpirun launch joins it before anything can fail
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      if (e.get_exit_code() == 0) return app.exit(e);
      std::cerr << name << ": usage error: " << e.what() << " (see --help)\n";
      return 2;
    }
    if (show_build) {
      std::cout << describe_build();
      return 0;
    }
    if (threads > 0) set_num_threads(threads);
    warn_if_debug_build(std::cerr);
    return body();
  } catch (const UsageError& e) {
    std::cerr << name << rank_label() << ": usage error: " << e.what() << "\n";
    return failed(2);
  } catch (const std::exception& e) {
    std::cerr << name << rank_label() << ": error: " << e.what() << "\n";
    return failed(1);
  }
}

std::vector<double> parse_number_list(const std::string& text, const std::string& option,
                                      std::size_t count) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string token;
  while (std::getline(stream, token, ',')) {
    char* end = nullptr;
    const double value = std::strtod(token.c_str(), &end);
    if (token.empty() || *end != '\0')
      throw UsageError(option + ": '" + token + "' is not a number (in '" + text + "')");
    values.push_back(value);
  }
  if (count > 0 && values.size() != count)
    throw UsageError(option + ": expected " + std::to_string(count) +
                     " comma-separated numbers, got " + std::to_string(values.size()) + " in '" +
                     text + "'");
  return values;
}

}  // namespace vqgrasp::tools
