// What every fuzz target shares: the parsers read files, so each input is first written to a
// file of this process's own (in TMPDIR, named by the target and the process id); and a parser
// may refuse an input only with a vqgrasp::Error: any other exception, a crash or a sanitizer
// report is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::fuzz {

/// A folder of this process's own for `target`'s files, made on first use.
inline std::filesystem::path scratch_dir(const std::string& target) {
  const char* tmp = std::getenv("TMPDIR");
  std::filesystem::path dir = std::filesystem::path(tmp != nullptr && *tmp ? tmp : "/tmp") /
                              ("vqgrasp_fuzz_" + target + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes the input to dir/name (replacing it) and returns that path.
inline std::filesystem::path write_input(const std::filesystem::path& dir, const std::string& name,
                                         const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = dir / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// Runs `parse`, letting through only the refusals the library promises.
template <typename Parse>
void expect_only_vqgrasp_errors(Parse&& parse) {
  try {
    parse();
  } catch (const vqgrasp::Error&) {
  }
}

}  // namespace vqgrasp::fuzz
