// Discovery of Cornell samples in the dataset's own folder layout.
#include "vqgrasp/data/cornell.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <regex>

#include "vqgrasp/data/rectangle_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace fs = std::filesystem;

namespace {
bool is_sample_folder(const fs::path& p) {
  const std::string name = p.filename().string();
  return name.size() == 2 && std::isdigit(static_cast<unsigned char>(name[0])) &&
         std::isdigit(static_cast<unsigned char>(name[1]));
}

// Numeric order of ids, then textual order ("100" and "0100" stay distinct).
bool id_less(const std::string& a, const std::string& b) {
  const std::string ta = a.substr(std::min(a.find_first_not_of('0'), a.size()));
  const std::string tb = b.substr(std::min(b.find_first_not_of('0'), b.size()));
  if (ta.size() != tb.size()) return ta.size() < tb.size();
  return ta != tb ? ta < tb : a < b;
}

struct Found {
  std::string folder;
  fs::path first_file;
  SampleFiles files;
};

void scan_folder(const fs::path& dir, const std::string& folder,
                 std::map<std::string, Found>& ids) {
  static const std::regex pattern(R"(pcd(\d+)(r\.png|cpos\.txt|cneg\.txt|d\.tiff|\.txt))");
  std::vector<fs::path> entries;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) entries.push_back(e.path());
  std::sort(entries.begin(), entries.end());
  for (const fs::path& path : entries) {
    std::smatch m;
    const std::string name = path.filename().string();
    if (!std::regex_match(name, m, pattern)) continue;
    const std::string id = m[1];
    auto [it, inserted] = ids.try_emplace(id, Found{folder, path, {}});
    if (!inserted && it->second.folder != folder)
      throw FileError(path.string(), "sample id " + id + " also appears as " +
                                         it->second.first_file.string() + " (duplicate id)");
    SampleFiles& f = it->second.files;
    const std::string kind = m[2];
    (kind == "r.png"      ? f.rgb
     : kind == "cpos.txt" ? f.positive
     : kind == "cneg.txt" ? f.negative
     : kind == "d.tiff"   ? f.depth
                          : f.point_cloud) = path;
  }
}
}  // namespace

DatasetContents read_cornell_folder(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw FileError(dir.string(), "not a folder");
  std::map<std::string, Found> ids;
  DatasetContents contents;
  try {
    scan_folder(dir, "", ids);
    std::vector<fs::path> folders;
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
      if (e.is_directory() && is_sample_folder(e.path())) folders.push_back(e.path());
    std::sort(folders.begin(), folders.end());
    for (const fs::path& folder : folders) scan_folder(folder, folder.filename().string(), ids);
  } catch (const fs::filesystem_error& e) {
    throw FileError(e.path1().string(), std::string("cannot list folder: ") + e.code().message());
  }

  std::vector<std::string> sorted;
  for (const auto& [id, found] : ids) sorted.push_back(id);
  std::sort(sorted.begin(), sorted.end(), id_less);
  for (const std::string& id : sorted) {
    const Found& found = ids.at(id);
    Sample s{id, found.folder, "pcd" + id, found.files, {}, {}, 0, 0, Framing::kAboutGrasps};
    if (found.files.rgb.empty() || found.files.positive.empty()) {
      const std::string missing = found.files.rgb.empty() && found.files.positive.empty()
                                      ? "r.png, cpos.txt"
                                  : found.files.rgb.empty() ? "r.png"
                                                            : "cpos.txt";
      contents.incomplete.push_back({id, found.folder, missing});
      if (!found.files.rgb.empty()) contents.unlabelled.push_back(std::move(s));
      continue;
    }
    RectangleFile pos = read_rectangle_file(s.files.positive);
    s.positives = std::move(pos.rectangles);
    s.dropped_nan_positive = pos.dropped_nan;
    if (!s.files.negative.empty()) {
      RectangleFile neg = read_rectangle_file(s.files.negative);
      s.negatives = std::move(neg.rectangles);
      s.dropped_nan_negative = neg.dropped_nan;
    }
    contents.samples.push_back(std::move(s));
  }
  return contents;
}

bool looks_like_cornell(const fs::path& dir) {
  static const std::regex pattern(R"(pcd\d+.*)");
  const auto has_pcd_file = [&](const fs::path& folder) {
    for (const fs::directory_entry& e : fs::directory_iterator(folder))
      if (e.is_regular_file() && std::regex_match(e.path().filename().string(), pattern))
        return true;
    return false;
  };
  if (has_pcd_file(dir)) return true;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (e.is_directory() && is_sample_folder(e.path()) && has_pcd_file(e.path())) return true;
  return false;
}

}  // namespace vqgrasp::data
