// Fuzz target: the labelling tool's request handling (label/label_api.hpp and the save parser
// under it) over a one-image folder of its own. An input is "METHOD PATH[?QUERY]\n" and a body;
// "@V" in the body becomes the image's current version, so saves reach the writer too. Every
// request must be answered (handle never throws) with a status the API promises, and the folder
// must afterwards hold nothing but the image and its two label files.
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "fuzz_input.hpp"
#include "vqgrasp/data/rectangle_file.hpp"
#include "vqgrasp/label/label_api.hpp"

namespace {
namespace fs = std::filesystem;
namespace label = vqgrasp::label;

struct Harness {
  fs::path folder;
  std::unique_ptr<label::LabelStore> store;
  std::unique_ptr<label::LabelApi> api;

  Harness() : folder(vqgrasp::fuzz::scratch_dir("label_request") / "cornell") {
    fs::create_directories(folder);
    cv::imwrite((folder / "pcd0100r.png").string(),
                cv::Mat(48, 64, CV_8UC3, cv::Scalar(9, 99, 199)));
    vqgrasp::data::write_rectangle_file(folder / "pcd0100cpos.txt", {});
    store = std::make_unique<label::LabelStore>(folder);
    api = std::make_unique<label::LabelApi>(
        *store, nullptr, label::Page{{"/", {"text/html", "<p>page</p>"}}}, nullptr);
  }
};

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

label::Request parse(const std::string& input, const std::string& version) {
  label::Request r;
  const std::size_t line_end = std::min(input.find('\n'), input.size());
  const std::string line = input.substr(0, line_end);
  const std::size_t space = std::min(line.find(' '), line.size());
  r.method = line.substr(0, space);
  std::string target = space < line.size() ? line.substr(space + 1) : "";
  if (const std::size_t q = target.find('?'); q != std::string::npos) {
    std::string query = target.substr(q + 1);
    target.resize(q);
    std::size_t start = 0;
    while (start <= query.size()) {
      const std::size_t end = std::min(query.find('&', start), query.size());
      const std::string pair = query.substr(start, end - start);
      const std::size_t eq = pair.find('=');
      r.query[pair.substr(0, eq)] = eq == std::string::npos ? "" : pair.substr(eq + 1);
      start = end + 1;
    }
  }
  r.path = target;
  r.body = line_end < input.size() ? replace_all(input.substr(line_end + 1), "@V", version) : "";
  return r;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Harness h;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const label::Request request = parse(input, h.store->labels("pcd0100").version);
  const label::Response response = h.api->handle(request);
  static const std::set<int> statuses = {200, 400, 403, 404, 405, 409, 413, 500};
  if (statuses.count(response.status) == 0) std::abort();
  // A 500 is a library error the page shows; here it can only be a bug.
  if (response.status == 500) std::abort();
  static const std::set<std::string> allowed = {"pcd0100r.png", "pcd0100cpos.txt",
                                                "pcd0100cneg.txt"};
  for (const fs::directory_entry& e : fs::directory_iterator(h.folder))
    if (allowed.count(e.path().filename().string()) == 0) std::abort();
  return 0;
}
