// cornell_info: what a Cornell or Jacquard dataset holds, per folder and in total (images, valid
// positive and negative rectangles, NaN drops, incomplete samples, objects, image sizes, spread
// of grasp openings and angles), as text or one JSON object ({images, grasps, objects, dropped}
// first); optionally a PNG contact sheet. It never writes into the dataset folder. Without DIR it
// reads the built-in synthetic dataset.
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "dataset_cli.hpp"
#include "tool_app.hpp"
#include "vqgrasp/data/contact_sheet.hpp"
#include "vqgrasp/data/summary.hpp"
#include "vqgrasp/data/synthetic_dataset.hpp"
#include "vqgrasp/io/png_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace {
namespace data = vqgrasp::data;
namespace fs = std::filesystem;

// True when `path` would land inside `dir` (after resolving both as far as they exist).
bool inside(const fs::path& path, const fs::path& dir) {
  const fs::path p = fs::weakly_canonical(fs::absolute(path));
  fs::path d = fs::weakly_canonical(fs::absolute(dir));
  if (d.filename().empty()) d = d.parent_path();  // a trailing separator
  return std::mismatch(d.begin(), d.end(), p.begin(), p.end()).first == d.end();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Count the images and grasp rectangles of a Cornell dataset (DIR and its two-digit "
      "subfolders) or a Jacquard one (DIR/<object>/); without DIR, the built-in synthetic "
      "dataset.",
      "cornell_info"};
  std::string dir, sheet;
  bool json = false;
  int sheet_count = 20;
  app.add_option("DIR", dir, "dataset folder (default: the built-in synthetic dataset)");
  vqgrasp::tools::DatasetArgs dataset_args;
  vqgrasp::tools::add_dataset_options(app, dataset_args);
  app.add_flag("--json", json, "print one JSON object on stdout");
  app.add_option("--sheet", sheet, "write a PNG contact sheet (positives green, negatives red)");
  app.add_option("--sheet-count", sheet_count, "samples on the contact sheet")
      ->check(vqgrasp::tools::at_least(1));
  return vqgrasp::tools::run_tool(app, argc, argv, [&] {
    fs::path root = dir;
    if (root.empty()) root = data::default_dataset();
    if (!sheet.empty() && inside(sheet, root))
      throw vqgrasp::UsageError("--sheet " + sheet + " is inside the dataset folder " +
                                root.string() + "; cornell_info never writes there");
    if (!sheet.empty() && fs::path(sheet).extension() != ".png")
      throw vqgrasp::UsageError("--sheet " + sheet + ": the contact sheet is a .png file");
    const data::GraspDataset dataset = vqgrasp::tools::open_dataset(root, dataset_args);
    const data::DatasetSummary s = data::summarise(dataset);
    if (!sheet.empty()) {
      data::ContactSheetOptions options;
      options.max_samples = sheet_count;
      vqgrasp::io::write_png(sheet, data::contact_sheet(dataset, options));
    }
    if (json) {
      std::cout << data::summary_json(dataset, s) << "\n";
      return 0;
    }
    std::cout << data::summary_text(dataset, s);
    if (!sheet.empty()) std::cout << "contact sheet: " << sheet << "\n";
    return 0;
  });
}
