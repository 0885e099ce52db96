// Counting and statistics over a grasping dataset (Cornell or Jacquard), and their text and JSON
// reports.
#include "vqgrasp/data/summary.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "vqgrasp/data/splits.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::data {
namespace {

nlohmann::json to_json(const Counts& c) {
  return {{"images", c.images},
          {"positive", c.positive},
          {"negative", c.negative},
          {"dropped_nan_positive", c.dropped_nan_positive},
          {"dropped_nan_negative", c.dropped_nan_negative},
          {"incomplete", c.incomplete}};
}

nlohmann::json to_json(const Spread& s) {
  return {{"n", s.n}, {"min", s.min}, {"max", s.max}, {"mean", s.mean}, {"stddev", s.stddev}};
}

void print_counts(std::ostream& out, const std::string& name, const Counts& c) {
  out << std::left << std::setw(8) << name << std::right << std::setw(7) << c.images
      << std::setw(10) << c.positive << std::setw(10) << c.negative << std::setw(9)
      << c.dropped_nan_positive << std::setw(9) << c.dropped_nan_negative << std::setw(12)
      << c.incomplete << "\n";
}

void print_spread(std::ostream& out, const std::string& name, const Spread& s,
                  const std::string& unit) {
  out << name << ": " << std::fixed << std::setprecision(1) << "min " << s.min << ", mean "
      << s.mean << ", max " << s.max << ", stddev " << s.stddev << " " << unit << " (n = " << s.n
      << ")\n";
}

Spread spread(const std::vector<double>& v) {
  Spread s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  double sum = 0, sq = 0;
  for (double x : v) sum += x;
  s.mean = sum / s.n;
  for (double x : v) sq += (x - s.mean) * (x - s.mean);
  s.stddev = std::sqrt(sq / s.n);
  return s;
}

// Samples directly in the dataset folder are listed under that folder's own name ("01" for
// cornell/01), or "." when it has none.
std::string folder_key(const std::string& folder, const std::filesystem::path& root) {
  if (!folder.empty()) return folder;
  std::filesystem::path p = root.lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  const std::string name = p.filename().string();
  return name.empty() || name == "." || name == ".." ? "." : name;
}
}  // namespace

cv::Size png_size(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char h[24] = {};
  if (!in.read(reinterpret_cast<char*>(h), sizeof h) || h[0] != 0x89 || h[1] != 'P' ||
      h[2] != 'N' || h[3] != 'G' || h[12] != 'I' || h[13] != 'H' || h[14] != 'D' || h[15] != 'R')
    throw FileError(path.string(), "not a PNG image");
  const auto be32 = [&](int at) {
    return static_cast<int>((h[at] << 24) | (h[at + 1] << 16) | (h[at + 2] << 8) | h[at + 3]);
  };
  return {be32(16), be32(20)};
}

DatasetSummary summarise(const GraspDataset& dataset) {
  DatasetSummary s;
  const std::vector<std::string> objects = dataset_objects(dataset);
  s.angle_histogram.assign(6, 0);
  std::vector<double> openings, jaws, angles;
  for (const Sample& sample : dataset.samples()) {
    Counts& f = s.folders[folder_key(sample.folder, dataset.root())];
    for (Counts* c : {&f, &s.total}) {
      c->images += 1;
      c->positive += static_cast<int>(sample.positives.size());
      c->negative += static_cast<int>(sample.negatives.size());
      c->dropped_nan_positive += sample.dropped_nan_positive;
      c->dropped_nan_negative += sample.dropped_nan_negative;
    }
    const cv::Size size = png_size(sample.files.rgb);
    s.image_sizes[std::to_string(size.width) + "x" + std::to_string(size.height)] += 1;
    for (const grasp::GraspRectangle& r : sample.positives) {
      openings.push_back(r.opening());
      jaws.push_back(r.jaw());
      const double degrees = rad_to_deg(r.angle());
      angles.push_back(degrees);
      s.angle_histogram[static_cast<std::size_t>(
          std::clamp(static_cast<int>((degrees + 90) / 30), 0, 5))] += 1;
    }
  }
  for (const IncompleteSample& inc : dataset.incomplete()) {
    s.folders[folder_key(inc.folder, dataset.root())].incomplete += 1;
    s.total.incomplete += 1;
  }
  s.objects = static_cast<int>(std::set<std::string>(objects.begin(), objects.end()).size());
  s.opening = spread(openings);
  s.jaw = spread(jaws);
  s.angle_degrees = spread(angles);
  return s;
}

std::string summary_json(const GraspDataset& dataset, const DatasetSummary& s) {
  nlohmann::json folders = nlohmann::json::object();
  for (const auto& [name, counts] : s.folders) folders[name] = to_json(counts);
  std::vector<nlohmann::json> incomplete;
  for (const IncompleteSample& i : dataset.incomplete())
    incomplete.push_back({{"id", i.id}, {"folder", i.folder}, {"missing", i.missing}});
  return nlohmann::json{{"path", dataset.root().string()},
                        {"dataset", to_string(dataset.kind())},
                        {"images", s.total.images},
                        {"grasps", s.total.positive},
                        {"objects", s.objects},
                        {"dropped", s.total.dropped_nan_positive + s.total.dropped_nan_negative},
                        {"total", to_json(s.total)},
                        {"folders", folders},
                        {"image_sizes", s.image_sizes},
                        {"opening_px", to_json(s.opening)},
                        {"jaw_px", to_json(s.jaw)},
                        {"angle_deg", to_json(s.angle_degrees)},
                        {"angle_histogram_30deg_from_-90", s.angle_histogram},
                        {"incomplete_samples", incomplete}}
      .dump();
}

std::string summary_text(const GraspDataset& dataset, const DatasetSummary& s) {
  std::ostringstream out;
  out << dataset.root().string() << "\n"
      << "folder   images  positive  negative  nan_pos  nan_neg  incomplete\n";
  for (const auto& [name, counts] : s.folders) print_counts(out, name, counts);
  print_counts(out, "total", s.total);
  out << "dataset: " << to_string(dataset.kind()) << ", " << s.objects
      << (s.objects == 1 ? " object" : " objects") << "\n";
  out << "image sizes:";
  for (const auto& [size, n] : s.image_sizes) out << " " << size << " x" << n;
  out << "\n";
  print_spread(out, "opening", s.opening, "px");
  print_spread(out, "jaw", s.jaw, "px");
  print_spread(out, "angle", s.angle_degrees, "deg");
  out << "angle histogram (30 deg bins from -90):";
  for (int n : s.angle_histogram) out << " " << n;
  out << "\n";
  for (const IncompleteSample& i : dataset.incomplete())
    out << "incomplete: " << (i.folder.empty() ? "" : i.folder + "/")
        << (dataset.kind() == DatasetKind::kCornell ? "pcd" : "") << i.id << " lacks " << i.missing
        << "\n";
  return out.str();
}

}  // namespace vqgrasp::data
