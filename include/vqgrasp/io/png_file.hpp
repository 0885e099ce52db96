// Writing an image as a PNG file atomically: a reader, or a later run, finds the old picture or
// the whole new one, never a part (charts, overlays and contact sheets are rewritten in place).
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>

namespace vqgrasp::io {

/// Encodes `image` (8-bit, 1, 3 or 4 channels) as PNG and writes it with write_atomically.
/// FileError naming `path` when it cannot be encoded or written; an old file is then untouched.
void write_png(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace vqgrasp::io
