// A Cornell grasping dataset as it ships: samples pcdNNNNr.png + pcdNNNNcpos.txt (pcdNNNNcneg.txt,
// pcdNNNNd.tiff and the pcdNNNN.txt point cloud optional) found in DIR or in its two-digit
// subfolders (01 ... 10; other subfolders are ignored), sorted by id. Rectangle files are parsed
// when the folder is read; images and depth are read on demand (data/sample.hpp).
#pragma once

#include <filesystem>

#include "vqgrasp/data/sample.hpp"

namespace vqgrasp::data {

/// Scans `dir` and parses every rectangle file. Throws FileError when `dir` is no folder, when
/// an id appears in two folders (naming both files) or when a rectangle file is malformed.
DatasetContents read_cornell_folder(const std::filesystem::path& dir);

/// True when `dir` or one of its two-digit subfolders holds a pcdNNNN file.
bool looks_like_cornell(const std::filesystem::path& dir);

}  // namespace vqgrasp::data
