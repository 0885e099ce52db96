// PNG encoding in memory, then the bytes through write_atomically.
#include "vqgrasp/io/png_file.hpp"

#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "vqgrasp/support/atomic_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::io {

void write_png(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  bool encoded = false;
  try {
    encoded = !image.empty() && cv::imencode(".png", image, bytes);
  } catch (const cv::Exception& e) {
    throw FileError(path.string(), "cannot encode the image as PNG: " + e.msg);
  }
  if (!encoded) throw FileError(path.string(), "cannot encode the image as PNG");
  write_atomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace vqgrasp::io
