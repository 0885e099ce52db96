// Counting and statistics over a Cornell dataset.
#include "vqgrasp/data/summary.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace {
constexpr double kPi = 3.14159265358979323846;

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

DatasetSummary summarise(const CornellDataset& dataset) {
  DatasetSummary s;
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
      const double degrees = r.angle() * 180 / kPi;
      angles.push_back(degrees);
      s.angle_histogram[static_cast<std::size_t>(
          std::clamp(static_cast<int>((degrees + 90) / 30), 0, 5))] += 1;
    }
  }
  for (const IncompleteSample& inc : dataset.incomplete()) {
    s.folders[folder_key(inc.folder, dataset.root())].incomplete += 1;
    s.total.incomplete += 1;
  }
  s.opening = spread(openings);
  s.jaw = spread(jaws);
  s.angle_degrees = spread(angles);
  return s;
}

}  // namespace vqgrasp::data
