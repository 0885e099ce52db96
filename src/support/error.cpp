// Message formatting of the error types.
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
namespace {
std::string file_message(const std::string& path, const std::string& what, long line) {
  return line > 0 ? path + ":" + std::to_string(line) + ": " + what : path + ": " + what;
}
}  // namespace

FileError::FileError(const std::string& path, const std::string& what, long line)
    : Error(file_message(path, what, line)), path_(path), line_(line) {}

}  // namespace vqgrasp
