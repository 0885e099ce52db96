// A folder of plain colour (and depth) images written in Cornell's layout.
#include "vqgrasp/label/image_import.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vqgrasp/support/atomic_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::label {
namespace fs = std::filesystem;

namespace {
constexpr int kFirstId = 100;
constexpr int kMaxImages = 9900;  // ids 0100 ... 9999

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The colour stem a depth file belongs to, or "" when `stem` is not a depth file's.
std::string depth_owner(const std::string& stem) {
  for (const std::string suffix : {"_depth", "-depth"}) {
    const std::string l = lower(stem);
    if (l.size() > suffix.size() && l.compare(l.size() - suffix.size(), suffix.size(), suffix) == 0)
      return stem.substr(0, stem.size() - suffix.size());
  }
  return "";
}

cv::Mat read_colour(const fs::path& path) {
  const cv::Mat raw = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (raw.empty()) throw FileError(path.string(), "cannot read the image");
  if (raw.depth() != CV_8U)
    throw FileError(path.string(),
                    "a colour image must have 8 bits a channel (is this depth? "
                    "name it <colour stem>_depth)");
  cv::Mat bgr;
  if (raw.channels() == 1)
    cv::cvtColor(raw, bgr, cv::COLOR_GRAY2BGR);
  else if (raw.channels() == 4)
    cv::cvtColor(raw, bgr, cv::COLOR_BGRA2BGR);
  else
    bgr = raw;
  return bgr;
}

cv::Mat read_depth_metres(const fs::path& path, const cv::Size& size, double scale) {
  const cv::Mat raw = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (raw.empty()) throw FileError(path.string(), "cannot read the depth image");
  if (raw.channels() != 1 || (raw.depth() != CV_16U && raw.depth() != CV_32F))
    throw FileError(path.string(),
                    "a depth image must be one channel of 16-bit integers or 32-bit floats");
  if (raw.size() != size)
    throw FileError(path.string(), "the depth image is " + std::to_string(raw.cols) + "x" +
                                       std::to_string(raw.rows) + ", its colour image " +
                                       std::to_string(size.width) + "x" +
                                       std::to_string(size.height));
  cv::Mat metres;
  raw.convertTo(metres, CV_32F, raw.depth() == CV_16U ? scale : 1.0);
  return metres;
}

void write_encoded(const fs::path& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(path.extension().string(), image, bytes))
    throw FileError(path.string(), "cannot encode the image");
  write_atomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
  });
}
}  // namespace

std::vector<ImportedImage> import_plain_images(const fs::path& source, const fs::path& destination,
                                               const ImportOptions& options) {
  if (!(options.depth_scale > 0) || !std::isfinite(options.depth_scale))
    throw ValueError("the depth scale must be a positive number of metres per unit");
  if (!fs::is_directory(source)) throw FileError(source.string(), "not a folder");
  if (fs::exists(destination) && (!fs::is_directory(destination) || !fs::is_empty(destination)))
    throw FileError(destination.string(),
                    "exists and is not an empty folder; import writes a "
                    "new Cornell-layout folder");
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(source))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::map<std::string, fs::path> depth_of;  // colour stem -> depth file
  std::vector<fs::path> colours;
  for (const fs::path& f : files) {
    const std::string ext = lower(f.extension().string());
    const std::string owner = depth_owner(f.stem().string());
    if (!owner.empty() && (ext == ".png" || ext == ".tif" || ext == ".tiff"))
      depth_of[owner] = f;
    else if (ext == ".png" || ext == ".jpg" || ext == ".jpeg")
      colours.push_back(f);
  }
  if (colours.empty())
    throw FileError(source.string(), "holds no colour image (.png, .jpg, .jpeg)");
  if (colours.size() > static_cast<std::size_t>(kMaxImages))
    throw FileError(source.string(), "holds " + std::to_string(colours.size()) +
                                         " colour images; Cornell's ids allow " +
                                         std::to_string(kMaxImages));
  for (const auto& entry : depth_of) {  // (no structured binding: clang 14 cannot capture one)
    const std::string& stem = entry.first;
    if (std::none_of(colours.begin(), colours.end(),
                     [&](const fs::path& c) { return c.stem().string() == stem; }))
      throw FileError(entry.second.string(),
                      "a depth image without its colour image " + stem + ".*");
  }

  fs::create_directories(destination);
  std::vector<ImportedImage> imported;
  std::string sources;
  for (std::size_t i = 0; i < colours.size(); ++i) {
    const int id = kFirstId + static_cast<int>(i);
    char name[16], folder[16];
    std::snprintf(name, sizeof name, "pcd%04d", id);
    std::snprintf(folder, sizeof folder, "%02d", id / 100);
    const fs::path dir = destination / folder;
    fs::create_directories(dir);
    ImportedImage image{name, colours[i], {}};
    const cv::Mat bgr = read_colour(colours[i]);
    write_encoded(dir / (image.name + "r.png"), bgr);
    if (const auto d = depth_of.find(colours[i].stem().string()); d != depth_of.end()) {
      image.depth = d->second;
      write_encoded(dir / (image.name + "d.tiff"),
                    read_depth_metres(d->second, bgr.size(), options.depth_scale));
    }
    sources += image.name + " " + colours[i].filename().string() +
               (image.depth.empty() ? "" : " " + image.depth.filename().string()) + "\n";
    imported.push_back(image);
  }
  write_text_atomically(destination / "sources.txt", sources);
  return imported;
}

}  // namespace vqgrasp::label
