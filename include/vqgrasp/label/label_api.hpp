// The labelling tool's HTTP interface as a function from a request to a response, with no server
// underneath (label_server.hpp puts one there; the fuzz target calls it directly):
//   GET /, /label.js, /label.css            the page (the files given at construction)
//   GET /api/info                           the folder, the number of images, proposals on or off
//   GET /api/images?order=O&seed=S          the images in order O (folder, uncertainty, random)
//   GET /api/images/NAME                    NAME's rectangles and their version
//   GET /api/images/NAME/image              its picture (PNG); /depth its depth drawn as a PNG
//   GET /api/images/NAME/proposals          the network's top grasps and its Q peak
//   PUT /api/images/NAME/labels             saves {version, positives, negatives} (save_request)
// A refused request (label/refusal.hpp) answers {"error": message} with the refusal's status and
// is logged; so is every save.
#pragma once

#include <functional>
#include <map>
#include <string>

#include "vqgrasp/label/label_store.hpp"
#include "vqgrasp/label/proposals.hpp"

namespace vqgrasp::label {

struct Request {
  std::string method;                        ///< "GET", "PUT", ...
  std::string path;                          ///< decoded, without the query
  std::map<std::string, std::string> query;  ///< decoded parameters
  std::string body;
};

struct Response {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
};

/// A file of the page: its bytes and content type, by the path it is served at ("/" for
/// index.html).
struct PageFile {
  std::string content_type;
  std::string bytes;
};
using Page = std::map<std::string, PageFile>;

/// Receives one line per refused request and per save.
using Log = std::function<void(const std::string&)>;

class LabelApi {
 public:
  /// `proposer` may be null (no checkpoint: no proposals, no uncertainty order). The store and
  /// the proposer must outlive the API.
  LabelApi(LabelStore& store, const Proposer* proposer, Page page, Log log);

  /// Never throws: errors become responses (a refusal's status, else 500 with the message).
  /// Thread-safe.
  Response handle(const Request& request) const;

 private:
  Response route(const Request& request) const;
  Response list(const Request& request) const;
  Response image_labels(const std::string& name) const;
  Response save(const std::string& name, const std::string& body) const;
  Response proposals(const std::string& name) const;
  Response depth(const std::string& name) const;

  LabelStore& store_;
  const Proposer* proposer_;
  Page page_;
  Log log_;
};

}  // namespace vqgrasp::label
