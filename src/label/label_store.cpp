// The label files of a Cornell-layout folder: listing, versioned reading, atomic saving.
#include "vqgrasp/label/label_store.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <sstream>

#include "vqgrasp/data/cornell.hpp"
#include "vqgrasp/data/rectangle_file.hpp"
#include "vqgrasp/label/refusal.hpp"
#include "vqgrasp/support/atomic_file.hpp"

namespace vqgrasp::label {
namespace fs = std::filesystem;

namespace {
// A file's bytes, or nothing when it does not exist.
std::optional<std::string> read_bytes(const fs::path& path) {
  if (!fs::exists(path)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path.string(), "cannot read file");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// FNV-1a 64 of both files (a missing file distinct from an empty one), as 16 hex digits.
std::string version_of(const std::optional<std::string>& positive,
                       const std::optional<std::string>& negative) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const auto feed = [&h](const std::optional<std::string>& bytes) {
    const std::string marker = bytes ? "present:" + std::to_string(bytes->size()) + ":" : "absent:";
    for (const char c : marker + bytes.value_or(""))
      h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
  };
  feed(positive);
  feed(negative);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}
}  // namespace

fs::path positive_file(const data::Sample& image) {
  return image.files.rgb.parent_path() / (image.name + "cpos.txt");
}

fs::path negative_file(const data::Sample& image) {
  return image.files.rgb.parent_path() / (image.name + "cneg.txt");
}

LabelStore::LabelStore(const fs::path& folder) {
  if (!fs::is_directory(folder)) throw FileError(folder.string(), "not a folder");
  folder_ = fs::canonical(folder);
  data::DatasetContents contents = data::read_cornell_folder(folder_);
  images_ = std::move(contents.samples);
  images_.insert(images_.end(), std::make_move_iterator(contents.unlabelled.begin()),
                 std::make_move_iterator(contents.unlabelled.end()));
  if (images_.empty())
    throw FileError(folder.string(),
                    "holds no image pcdNNNNr.png (in it or in its two-digit subfolders); "
                    "`vqgrasp_label import` makes such a folder from plain images");
  std::sort(images_.begin(), images_.end(), [](const data::Sample& a, const data::Sample& b) {
    return a.id.size() != b.id.size() ? a.id.size() < b.id.size() : a.id < b.id;
  });
  sizes_.resize(images_.size());
}

const data::Sample& LabelStore::image(const std::string& name) const {
  const auto it = std::find_if(images_.begin(), images_.end(),
                               [&](const data::Sample& s) { return s.name == name; });
  if (it == images_.end())
    throw Refusal(RefusalKind::kNotFound, "no image named '" + name + "' in " + folder_.string());
  return *it;
}

fs::path LabelStore::confined(const fs::path& path) const {
  const fs::path resolved = fs::weakly_canonical(path);
  const auto [end, unused] =
      std::mismatch(folder_.begin(), folder_.end(), resolved.begin(), resolved.end());
  if (end != folder_.end())
    throw Refusal(RefusalKind::kForbidden, path.string() + " resolves to " + resolved.string() +
                                               ", outside the folder " + folder_.string());
  return resolved;
}

ImageLabels LabelStore::labels(const std::string& name) const {
  const data::Sample& s = image(name);
  const fs::path positive = confined(positive_file(s));
  const fs::path negative = confined(negative_file(s));
  ImageLabels out;
  out.version = version_of(read_bytes(positive), read_bytes(negative));
  out.labelled = fs::exists(positive);
  if (out.labelled) {
    data::RectangleFile file = data::read_rectangle_file(positive);
    out.positives = std::move(file.rectangles);
    out.dropped_nan += file.dropped_nan;
  }
  if (fs::exists(negative)) {
    data::RectangleFile file = data::read_rectangle_file(negative);
    out.negatives = std::move(file.rectangles);
    out.dropped_nan += file.dropped_nan;
  }
  return out;
}

cv::Size LabelStore::image_size(const std::string& name) const {
  const data::Sample& s = image(name);
  const std::size_t index = static_cast<std::size_t>(&s - images_.data());
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!sizes_[index].empty()) return sizes_[index];
  }
  const cv::Mat picture = cv::imread(confined(s.files.rgb).string(), cv::IMREAD_UNCHANGED);
  if (picture.empty()) throw FileError(s.files.rgb.string(), "cannot read the image");
  const std::lock_guard<std::mutex> lock(mutex_);
  sizes_[index] = picture.size();
  return picture.size();
}

std::string LabelStore::image_bytes(const std::string& name) const {
  const data::Sample& s = image(name);
  const std::optional<std::string> bytes = read_bytes(confined(s.files.rgb));
  if (!bytes) throw FileError(s.files.rgb.string(), "the image is gone");
  return *bytes;
}

bool LabelStore::has_depth(const std::string& name) const {
  const data::Sample& s = image(name);
  return !s.files.depth.empty() || !s.files.point_cloud.empty();
}

cv::Mat LabelStore::depth(const std::string& name) const {
  data::Sample s = image(name);
  if (!has_depth(name)) throw Refusal(RefusalKind::kNotFound, name + " has no depth image");
  if (!s.files.depth.empty()) s.files.depth = confined(s.files.depth);
  if (!s.files.point_cloud.empty()) s.files.point_cloud = confined(s.files.point_cloud);
  s.files.rgb = confined(s.files.rgb);
  return data::load_depth(s);
}

std::string LabelStore::save(const std::string& name,
                             const std::vector<grasp::GraspRectangle>& positives,
                             const std::vector<grasp::GraspRectangle>& negatives,
                             const std::string& expected_version) {
  const data::Sample& s = image(name);
  const fs::path positive = confined(positive_file(s));
  const fs::path negative = confined(negative_file(s));
  const std::lock_guard<std::mutex> lock(mutex_);
  const std::string current = version_of(read_bytes(positive), read_bytes(negative));
  if (current != expected_version)
    throw Refusal(RefusalKind::kConflict,
                  "the labels of " + name + " changed since they were loaded (version " +
                      expected_version + ", now " + current + "); reload the image");
  const std::string positive_text = data::format_rectangle_file(positives);
  const std::string negative_text = data::format_rectangle_file(negatives);
  write_text_atomically(positive, positive_text);
  write_text_atomically(negative, negative_text);
  return version_of(positive_text, negative_text);
}

}  // namespace vqgrasp::label
