// Turning a folder of plain images into a Cornell-layout folder that the labelling tool,
// training and evaluation read as they read Cornell: each colour image (PNG or JPEG, 8-bit, grey
// or colour), in file-name order, becomes DEST/NN/pcdNNNNr.png (ids from 0100, NN = id / 100),
// and its depth image, when there is one, DEST/NN/pcdNNNNd.tiff (float32 metres, 0 where the
// camera saw nothing; readers inpaint it). A depth image is the file named like its colour image
// with "_depth" (or "-depth") after the stem, e.g. frame7.png and frame7_depth.png: 16-bit PNG or
// TIFF in depth units (scaled by ImportOptions::depth_scale; a RealSense's is 1 mm), or float32
// TIFF in metres. DEST/sources.txt lists which file became which image. No label file is written.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace vqgrasp::label {

struct ImportOptions {
  double depth_scale = 0.001;  ///< metres per unit of a 16-bit depth image
};

struct ImportedImage {
  std::string name;              ///< "pcd0100"
  std::filesystem::path colour;  ///< the source files
  std::filesystem::path depth;   ///< empty without depth
};

/// Imports `source` (its files, not subfolders) into `destination`, which must not exist or be
/// empty. FileError naming the file for an unreadable image, a depth image of another size or
/// type than allowed, a depth image without its colour image, no colour image at all, or more
/// than 9900 images; ValueError for a depth_scale that is not positive.
std::vector<ImportedImage> import_plain_images(const std::filesystem::path& source,
                                               const std::filesystem::path& destination,
                                               const ImportOptions& options = {});

}  // namespace vqgrasp::label
