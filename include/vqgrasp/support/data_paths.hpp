// Where the files that ship with vqgrasp (data/ in the source tree, share/vqgrasp when installed)
// are found at run time, and the per-user cache folder for generated data.
#pragma once

#include <filesystem>
#include <string>

namespace vqgrasp {

/// The data folder: $VQG_DATA_DIR if set, else <executable>/../share/vqgrasp, else the source
/// tree's data/ (a build tree), else the install prefix's share/vqgrasp. Throws FileError naming
/// every place tried when none exists.
std::filesystem::path data_dir();

/// data_dir() / relative, which must exist (FileError naming the full path otherwise).
std::filesystem::path data_file(const std::string& relative);

/// $XDG_CACHE_HOME/vqgrasp, else $HOME/.cache/vqgrasp (not created here).
std::filesystem::path cache_dir();

}  // namespace vqgrasp
