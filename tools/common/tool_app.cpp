// Shared start-up and error handling of the command-line tools.
#include "tool_app.hpp"

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <exception>
#include <filesystem>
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

// CLI11 reads "nan" and "inf" as numbers, and its ranges let NaN through; no flag of a tool means
// either, so every number flag given on `app` or a subcommand it ran is checked here.
void refuse_non_finite_numbers(CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    if (o->count() == 0 || o->get_type_name().rfind("FLOAT", 0) != 0) continue;
    for (const std::string& text : o->results())
      if (!std::isfinite(std::strtod(text.c_str(), nullptr)))
        throw UsageError(o->get_name() + ": '" + text + "' is not a finite number");
  }
  for (CLI::App* sub : app.get_subcommands()) refuse_non_finite_numbers(*sub);
}

// std::filesystem's "filesystem error: OPERATION: REASON [PATH]" as "PATH: OPERATION: REASON".
std::string filesystem_message(const std::filesystem::filesystem_error& e) {
  std::string what = e.what();
  const std::string prefix = "filesystem error: ";
  if (what.rfind(prefix, 0) == 0) what.erase(0, prefix.size());
  const std::size_t bracket = what.find(" [");
  if (bracket != std::string::npos) what.erase(bracket);
  return e.path1().empty() ? what : e.path1().string() + ": " + what;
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
      ->check(at_least(0));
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
    refuse_non_finite_numbers(app);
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
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << name << rank_label() << ": error: " << filesystem_message(e) << "\n";
    return failed(1);
  } catch (const std::exception& e) {
    std::cerr << name << rank_label() << ": error: " << e.what() << "\n";
    return failed(1);
  }
}

NewOutputFolder::NewOutputFolder(const std::filesystem::path& dir)
    : unwinding_(std::uncaught_exceptions()) {
  std::error_code error;
  for (std::filesystem::path p = std::filesystem::absolute(dir, error);
       !p.empty() && !std::filesystem::exists(p, error) && p != p.parent_path();
       p = p.parent_path())
    created_ = p;
}

NewOutputFolder::~NewOutputFolder() {
  if (created_.empty() || std::uncaught_exceptions() <= unwinding_) return;
  std::error_code error;
  for (auto it = std::filesystem::recursive_directory_iterator(created_, error);
       !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error))
    if (!it->is_directory(error)) return;  // a file was written: keep everything
  if (!error) std::filesystem::remove_all(created_, error);
}

CLI::Option* add_precision_option(CLI::App& app, std::string& text) {
  return app
      .add_option("--precision", text,
                  "the convolutions' precision: fp32, or bf16 (mixed: bf16 inputs, fp32 sums, "
                  "weights and checkpoints; on a CPU without AVX-512 BF16 it says so and runs "
                  "fp32); default: VQG_PRECISION, else fp32")
      ->check(CLI::IsMember({"fp32", "bf16"}));
}

std::vector<double> parse_number_list(const std::string& text, const std::string& option,
                                      std::size_t count) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string token;
  while (std::getline(stream, token, ',')) {
    char* end = nullptr;
    const double value = std::strtod(token.c_str(), &end);
    if (token.empty() || *end != '\0' || !std::isfinite(value))
      throw UsageError(option + ": '" + token + "' is not a finite number (in '" + text + "')");
    values.push_back(value);
  }
  if (count > 0 && values.size() != count)
    throw UsageError(option + ": expected " + std::to_string(count) +
                     " comma-separated numbers, got " + std::to_string(values.size()) + " in '" +
                     text + "'");
  return values;
}

}  // namespace vqgrasp::tools
