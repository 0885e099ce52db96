// A request the labelling tool refuses, and why: what was asked for does not exist, lies outside
// the folder, is malformed or too large, or the label file changed since the page loaded it. The
// kind decides the HTTP status the server answers with; the message says what is wrong.
#pragma once

#include <string>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::label {

enum class RefusalKind {
  kBadRequest = 400,  ///< malformed JSON, rectangles, names or parameters
  kForbidden = 403,   ///< a file that resolves outside the folder (a symlink out)
  kNotFound = 404,    ///< no such image or page
  kNotAllowed = 405,  ///< a method the path does not take
  kConflict = 409,    ///< the label files changed since the version the request names
  kTooLarge = 413,    ///< a body or list beyond the limits
};

class Refusal : public ValueError {
 public:
  Refusal(RefusalKind kind, const std::string& message) : ValueError(message), kind_(kind) {}
  RefusalKind kind() const { return kind_; }
  int status() const { return static_cast<int>(kind_); }

 private:
  RefusalKind kind_;
};

}  // namespace vqgrasp::label
