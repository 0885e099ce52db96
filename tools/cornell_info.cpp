// cornell_info: what a Cornell-format dataset holds, per folder and in total (images, valid
// positive and negative rectangles, NaN drops, incomplete samples, image sizes, spread of grasp
// openings and angles), as text or one JSON object; optionally a PNG contact sheet. It never
// writes into the dataset folder. Without DIR it reads the built-in synthetic dataset.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>

#include "tool_app.hpp"
#include "vqgrasp/data/contact_sheet.hpp"
#include "vqgrasp/data/summary.hpp"
#include "vqgrasp/data/synthetic_dataset.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/progress.hpp"

namespace {
namespace data = vqgrasp::data;
namespace fs = std::filesystem;

nlohmann::json to_json(const data::Counts& c) {
  return {{"images", c.images},
          {"positive", c.positive},
          {"negative", c.negative},
          {"dropped_nan_positive", c.dropped_nan_positive},
          {"dropped_nan_negative", c.dropped_nan_negative},
          {"incomplete", c.incomplete}};
}

nlohmann::json to_json(const data::Spread& s) {
  return {{"n", s.n}, {"min", s.min}, {"max", s.max}, {"mean", s.mean}, {"stddev", s.stddev}};
}

void print_counts(const std::string& name, const data::Counts& c) {
  std::cout << std::left << std::setw(8) << name << std::right << std::setw(7) << c.images
            << std::setw(10) << c.positive << std::setw(10) << c.negative << std::setw(9)
            << c.dropped_nan_positive << std::setw(9) << c.dropped_nan_negative << std::setw(12)
            << c.incomplete << "\n";
}

void print_spread(const std::string& name, const data::Spread& s, const std::string& unit) {
  std::cout << name << ": " << std::fixed << std::setprecision(1) << "min " << s.min << ", mean "
            << s.mean << ", max " << s.max << ", stddev " << s.stddev << " " << unit
            << " (n = " << s.n << ")\n";
}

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
      "Count the images and grasp rectangles of a Cornell-format dataset (DIR and its "
      "two-digit subfolders); without DIR, the built-in synthetic dataset.",
      "cornell_info"};
  std::string dir, sheet;
  bool json = false;
  int sheet_count = 20;
  app.add_option("DIR", dir, "dataset folder (default: the built-in synthetic dataset)");
  app.add_flag("--json", json, "print one JSON object on stdout");
  app.add_option("--sheet", sheet, "write a PNG contact sheet (positives green, negatives red)");
  app.add_option("--sheet-count", sheet_count, "samples on the contact sheet")
      ->check(CLI::PositiveNumber);
  return vqgrasp::tools::run_tool(app, argc, argv, [&] {
    fs::path root = dir;
    if (root.empty()) {
      const data::SyntheticOptions options = data::default_synthetic_options();
      std::optional<vqgrasp::ProgressLine> progress;  // only when the cache is being filled
      root = data::synthetic_dataset(options, [&](int done) {
        if (!progress) progress.emplace("synthetic images", options.count);
        progress->update(done);
      });
    }
    if (!sheet.empty() && inside(sheet, root))
      throw vqgrasp::UsageError("--sheet " + sheet + " is inside the dataset folder " +
                                root.string() + "; cornell_info never writes there");
    if (!sheet.empty() && fs::path(sheet).extension() != ".png")
      throw vqgrasp::UsageError("--sheet " + sheet + ": the contact sheet is a .png file");
    const data::CornellDataset dataset(root);
    const data::DatasetSummary s = data::summarise(dataset);
    if (!sheet.empty()) {
      data::ContactSheetOptions options;
      options.max_samples = sheet_count;
      if (!cv::imwrite(sheet, data::contact_sheet(dataset, options)))
        throw vqgrasp::FileError(sheet, "cannot write the contact sheet");
    }
    if (json) {
      nlohmann::json folders = nlohmann::json::object();
      for (const auto& [name, counts] : s.folders) folders[name] = to_json(counts);
      std::vector<nlohmann::json> incomplete;
      for (const data::IncompleteSample& i : dataset.incomplete())
        incomplete.push_back({{"id", i.id}, {"folder", i.folder}, {"missing", i.missing}});
      std::cout << nlohmann::json{{"path", root.string()},
                                  {"total", to_json(s.total)},
                                  {"folders", folders},
                                  {"image_sizes", s.image_sizes},
                                  {"opening_px", to_json(s.opening)},
                                  {"jaw_px", to_json(s.jaw)},
                                  {"angle_deg", to_json(s.angle_degrees)},
                                  {"angle_histogram_30deg_from_-90", s.angle_histogram},
                                  {"incomplete_samples", incomplete}}
                       .dump()
                << "\n";
      return 0;
    }
    std::cout << root.string() << "\n"
              << "folder   images  positive  negative  nan_pos  nan_neg  incomplete\n";
    for (const auto& [name, counts] : s.folders) print_counts(name, counts);
    print_counts("total", s.total);
    std::cout << "image sizes:";
    for (const auto& [size, n] : s.image_sizes) std::cout << " " << size << " x" << n;
    std::cout << "\n";
    print_spread("opening", s.opening, "px");
    print_spread("jaw", s.jaw, "px");
    print_spread("angle", s.angle_degrees, "deg");
    std::cout << "angle histogram (30 deg bins from -90):";
    for (int n : s.angle_histogram) std::cout << " " << n;
    std::cout << "\n";
    for (const data::IncompleteSample& i : dataset.incomplete())
      std::cout << "incomplete: " << (i.folder.empty() ? "" : i.folder + "/") << "pcd" << i.id
                << " lacks " << i.missing << "\n";
    if (!sheet.empty()) std::cout << "contact sheet: " << sheet << "\n";
    return 0;
  });
}
