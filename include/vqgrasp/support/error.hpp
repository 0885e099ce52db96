// The error types of vqgrasp: every exception the library throws derives from vqgrasp::Error, and
// its message names what is at fault (the file and line, the op, the shapes).
#pragma once

#include <stdexcept>
#include <string>

namespace vqgrasp {

/// Base of every exception thrown by vqgrasp.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// A tensor shape does not fit an op; the message names the op and the shapes.
class ShapeError : public Error {
 public:
  using Error::Error;
};

/// A value is outside what a function accepts (a ratio outside (0, 1], an unknown name, ...).
class ValueError : public Error {
 public:
  using Error::Error;
};

/// A file cannot be read or written, or its contents are malformed.
class FileError : public Error {
 public:
  /// "path: what" or, with line > 0, "path:line: what".
  FileError(const std::string& path, const std::string& what, long line = 0);
  const std::string& path() const { return path_; }
  long line() const { return line_; }

 private:
  std::string path_;
  long line_;
};

/// A command-line tool was called with arguments that do not fit (tools exit with status 2).
class UsageError : public Error {
 public:
  using Error::Error;
};

}  // namespace vqgrasp
