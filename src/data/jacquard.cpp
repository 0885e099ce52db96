// Discovery of Jacquard samples in the dataset's own folder layout (one folder an object).
#include "vqgrasp/data/jacquard.hpp"

#include <algorithm>
#include <map>
#include <regex>

#include "vqgrasp/data/jacquard_grasp_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace fs = std::filesystem;

namespace {
const std::regex& file_pattern() {
  static const std::regex pattern(
      R"((\d+)_([^_]+)_(RGB\.png|grasps\.txt|perfect_depth\.tiff|stereo_depth\.tiff|mask\.png))");
  return pattern;
}

std::vector<fs::path> sorted_entries(const fs::path& dir, bool folders) {
  std::vector<fs::path> entries;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (folders ? e.is_directory() : e.is_regular_file()) entries.push_back(e.path());
  std::sort(entries.begin(), entries.end());
  return entries;
}

struct Found {
  SampleFiles files;
  fs::path perfect_depth, stereo_depth;
};

// The samples of one object folder, by image number.
std::map<long, Found> scan_object(const fs::path& folder) {
  const std::string object = folder.filename().string();
  std::map<long, Found> images;
  for (const fs::path& path : sorted_entries(folder, false)) {
    std::smatch m;
    const std::string name = path.filename().string();
    if (!std::regex_match(name, m, file_pattern())) continue;
    if (m[2] != object)
      throw FileError(path.string(), "names object " + std::string(m[2]) +
                                         " but lies in the folder of object " + object);
    Found& f = images[std::stol(m[1])];
    const std::string kind = m[3];
    (kind == "RGB.png"              ? f.files.rgb
     : kind == "grasps.txt"         ? f.files.positive
     : kind == "perfect_depth.tiff" ? f.perfect_depth
     : kind == "stereo_depth.tiff"  ? f.stereo_depth
                                    : f.files.mask) = path;
  }
  return images;
}
}  // namespace

DatasetContents read_jacquard_folder(const fs::path& dir, JacquardDepth depth) {
  if (!fs::is_directory(dir)) throw FileError(dir.string(), "not a folder");
  DatasetContents contents;
  try {
    for (const fs::path& folder : sorted_entries(dir, true)) {
      const std::string object = folder.filename().string();
      for (auto& [number, found] : scan_object(folder)) {
        const std::string id = std::to_string(number) + "_" + object;
        Sample s{id, object, id, found.files, {}, {}, 0, 0, Framing::kWholeImage};
        s.files.depth = depth == JacquardDepth::kPerfect ? found.perfect_depth : found.stereo_depth;
        if (found.files.rgb.empty() || found.files.positive.empty()) {
          const std::string missing = found.files.rgb.empty() && found.files.positive.empty()
                                          ? "RGB.png, grasps.txt"
                                      : found.files.rgb.empty() ? "RGB.png"
                                                                : "grasps.txt";
          contents.incomplete.push_back({id, object, missing});
          if (!found.files.rgb.empty()) contents.unlabelled.push_back(std::move(s));
          continue;
        }
        JacquardGraspFile grasps = read_jacquard_grasp_file(s.files.positive);
        s.positives = std::move(grasps.rectangles);
        s.dropped_nan_positive = grasps.dropped_nan;
        contents.samples.push_back(std::move(s));
      }
    }
  } catch (const fs::filesystem_error& e) {
    throw FileError(e.path1().string(), std::string("cannot list folder: ") + e.code().message());
  }
  return contents;
}

bool looks_like_jacquard(const fs::path& dir) {
  for (const fs::path& folder : sorted_entries(dir, true))
    for (const fs::path& path : sorted_entries(folder, false)) {
      std::smatch m;
      const std::string name = path.filename().string();
      if (std::regex_match(name, m, file_pattern()) && m[2] == folder.filename().string() &&
          (m[3] == "grasps.txt" || m[3] == "RGB.png"))
        return true;
    }
  return false;
}

bool is_jacquard_image_name(const fs::path& path) {
  std::smatch m;
  const std::string name = path.filename().string();
  return std::regex_match(name, m, file_pattern()) && m[3] == "RGB.png";
}

}  // namespace vqgrasp::data
