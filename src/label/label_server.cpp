// cpp-httplib under the labelling API.
#include "vqgrasp/label/label_server.hpp"

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "vqgrasp/label/save_request.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::label {

struct LabelServer::Impl {
  explicit Impl(const LabelApi& a) : api(a) {}
  const LabelApi& api;
  httplib::Server server;
  bool bound = false;
  std::atomic<bool> started{false};   // run() was entered
  std::atomic<bool> finished{false};  // run() returned
  std::atomic<bool> stopping{false};  // stop() was called
};

LabelServer::LabelServer(const LabelApi& api) : impl_(std::make_unique<Impl>(api)) {
  const auto handler = [this](const httplib::Request& in, httplib::Response& out) {
    Request request{in.method, in.path, {}, in.body};
    for (const auto& [key, value] : in.params) request.query.emplace(key, value);
    const Response response = impl_->api.handle(request);
    out.status = response.status;
    out.set_content(response.body, response.content_type.c_str());
    out.set_header("Cache-Control", "no-store");
  };
  // Bodies a little beyond the API's limit reach it (which refuses and logs them); larger ones
  // httplib refuses itself with 413.
  impl_->server.set_payload_max_length(2 * kMaxBodyBytes);
  impl_->server.Get(".*", handler);
  impl_->server.Put(".*", handler);
  impl_->server.Post(".*", handler);
  impl_->server.Delete(".*", handler);
  impl_->server.Patch(".*", handler);
}

LabelServer::~LabelServer() {
  stop();
}

int LabelServer::bind(const std::string& host, int port) {
  const int bound = port == 0 ? impl_->server.bind_to_any_port(host)
                              : (impl_->server.bind_to_port(host, port) ? port : -1);
  if (bound < 0)
    throw Error("cannot listen on " + host + ":" + std::to_string(port) +
                " (address in use, or not an address of this machine)");
  impl_->bound = true;
  return bound;
}

void LabelServer::run() {
  if (!impl_->bound) throw Error("LabelServer::run: bind() first");
  impl_->started = true;
  if (!impl_->stopping) impl_->server.listen_after_bind();
  impl_->finished = true;
}

void LabelServer::stop() {
  // httplib's stop() does nothing before its accept loop runs: a run() that has not begun sees
  // `stopping` and returns at once; one that has begun is waited for until it accepts.
  impl_->stopping = true;
  while (impl_->started && !impl_->finished && !impl_->server.is_running())
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  impl_->server.stop();
}

}  // namespace vqgrasp::label
