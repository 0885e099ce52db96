// vqgrasp_label: the browser tool for labelling grasp rectangles (docs/labelling.md). It serves
// the page over a Cornell-layout folder on 127.0.0.1 (another address only with --host), with a
// network's proposals and uncertainty order when given --checkpoint; `vqgrasp_label import`
// turns a folder of plain images into such a folder, `vqgrasp_label proposals` writes the
// network's proposals as prediction files. Ctrl-C (SIGINT) or SIGTERM stops the server.
#include <pthread.h>
#include <signal.h>

#include <iostream>
#include <memory>
#include <thread>

#include "label_page.hpp"
#include "tool_app.hpp"
#include "vqgrasp/label/image_import.hpp"
#include "vqgrasp/label/label_server.hpp"
#include "vqgrasp/support/error.hpp"

namespace {
namespace fs = std::filesystem;
namespace label = vqgrasp::label;

int serve(const std::string& data, const std::string& checkpoint, int proposals,
          const std::string& host, int port) {
  if (data.empty()) throw vqgrasp::UsageError("--data FOLDER is required (or: import SRC DEST)");
  label::LabelStore store(data);
  std::unique_ptr<label::Proposer> proposer;
  if (!checkpoint.empty()) proposer = std::make_unique<label::Proposer>(checkpoint, proposals);
  const label::LabelApi api(
      store, proposer.get(), vqgrasp::tools::label_page(),
      [](const std::string& line) { std::cerr << "vqgrasp_label: " << line << std::endl; });
  label::LabelServer server(api);
  // SIGINT and SIGTERM go to one thread that stops the server; the others never see them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  const int bound = server.bind(host, port);
  std::cerr << "vqgrasp_label: serving " << store.folder().string() << " (" << store.images().size()
            << " images"
            << (proposer ? ", proposals from " + checkpoint : std::string(", no proposals"))
            << ") at http://" << host << ":" << bound << "/" << std::endl;
  std::thread stopper([&] {
    int signal = 0;
    sigwait(&stop_signals, &signal);
    server.stop();
  });
  server.run();
  pthread_kill(stopper.native_handle(), SIGTERM);  // when run() ended for another reason
  stopper.join();
  std::cerr << "vqgrasp_label: stopped" << std::endl;
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Label grasp rectangles in a browser: serves a page over a Cornell-layout folder (images "
      "pcdNNNNr.png, labels pcdNNNNcpos.txt / cneg.txt written as you draw), with a network's "
      "proposals when given a checkpoint. `vqgrasp_label import SRC DEST` makes such a folder "
      "from plain images.",
      "vqgrasp_label"};
  std::string data, checkpoint, host = "127.0.0.1";
  int port = 8765, proposals = 3;
  app.add_option("--data", data, "the Cornell-layout folder to label");
  app.add_option("--checkpoint", checkpoint, "a grasp network's checkpoint for proposals");
  app.add_option("--proposals", proposals, "proposals shown per image")
      ->check(vqgrasp::tools::at_least(1));
  app.add_option("--host", host, "the address to serve on (default 127.0.0.1: this machine only)");
  app.add_option("--port", port, "the port (0: any free one, printed at start)")
      ->check(CLI::Range(0, 65535));
  CLI::App* import = app.add_subcommand("import", "make a Cornell-layout folder of plain images");
  std::string source, destination;
  label::ImportOptions import_options;
  import->add_option("SRC", source, "folder of colour images (and <stem>_depth images)")
      ->required();
  import->add_option("DEST", destination, "the new Cornell-layout folder")->required();
  import->add_option("--depth-scale", import_options.depth_scale,
                     "metres per unit of a 16-bit depth image (default 0.001: millimetres)");
  CLI::App* export_proposals = app.add_subcommand(
      "proposals",
      "write --checkpoint's proposals for every image of --data as pcdNNNNgrasps.txt "
      "files (for evaluate_iou --predictions)");
  std::string proposals_out;
  export_proposals->add_option("OUT", proposals_out, "the folder to write (outside --data)")
      ->required();
  return vqgrasp::tools::run_tool(app, argc, argv, [&] {
    if (export_proposals->parsed()) {
      if (data.empty() || checkpoint.empty())
        throw vqgrasp::UsageError("proposals needs --data and --checkpoint");
      const label::LabelStore store(data);
      const label::Proposer proposer(checkpoint, proposals);
      const int written = label::write_proposals(store, proposer, proposals_out);
      std::cout << "wrote the proposals of " << written << " images to " << proposals_out << "\n";
      return 0;
    }
    if (!import->parsed()) return serve(data, checkpoint, proposals, host, port);
    if (!(import_options.depth_scale > 0))
      throw vqgrasp::UsageError("--depth-scale must be a positive number of metres per unit");
    const vqgrasp::tools::NewOutputFolder guard(destination);
    const auto imported = label::import_plain_images(source, destination, import_options);
    int with_depth = 0;
    for (const label::ImportedImage& image : imported) with_depth += !image.depth.empty();
    std::cout << "imported " << imported.size() << " images (" << with_depth << " with depth) into "
              << destination << "; sources.txt lists them\n";
    return 0;
  });
}
