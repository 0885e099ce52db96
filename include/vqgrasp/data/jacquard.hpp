// A Jacquard dataset in its original layout: DIR/<object id>/<n>_<object id>_RGB.png with
// _grasps.txt (required), _perfect_depth.tiff, _stereo_depth.tiff and _mask.png (optional), one
// folder an object. Samples are sorted by object folder, then by n; grasp files are parsed when
// the folder is read, images and depth on demand. Images are 1024x1024 and framed whole
// (Framing::kWholeImage: resized to the network side, as dougsm/ggcnn does).
#pragma once

#include <filesystem>

#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/sample.hpp"

namespace vqgrasp::data {

/// Scans the object folders of `dir`. The sample's depth file is the perfect or the stereo depth
/// as `depth` asks (empty when that one is absent). FileError when `dir` is no folder, when a
/// file of an object folder names another object, or when a grasp file is malformed.
DatasetContents read_jacquard_folder(const std::filesystem::path& dir,
                                     JacquardDepth depth = JacquardDepth::kPerfect);

/// True when some subfolder of `dir` holds a file named <n>_<that folder>_grasps.txt or _RGB.png.
bool looks_like_jacquard(const std::filesystem::path& dir);

/// True when the file is named as a Jacquard image is: <n>_<object>_RGB.png.
bool is_jacquard_image_name(const std::filesystem::path& path);

}  // namespace vqgrasp::data
