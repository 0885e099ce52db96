// The HTTP server under the labelling API (cpp-httplib, header-only, private to this file's
// implementation): binds an address (127.0.0.1 unless told otherwise) and a port (0: any free
// one), hands every request to LabelApi::handle, and refuses bodies beyond the API's limit.
#pragma once

#include <memory>
#include <string>

#include "vqgrasp/label/label_api.hpp"

namespace vqgrasp::label {

class LabelServer {
 public:
  /// `api` must outlive the server.
  explicit LabelServer(const LabelApi& api);
  ~LabelServer();
  LabelServer(const LabelServer&) = delete;
  LabelServer& operator=(const LabelServer&) = delete;

  /// Binds `host`:`port` and returns the port (the chosen one for port 0). Error naming the
  /// address when it cannot be bound.
  int bind(const std::string& host, int port);
  /// Answers requests until stop() is called (from another thread or a signal handler's
  /// thread). Requires bind().
  void run();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vqgrasp::label
