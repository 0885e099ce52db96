// Writing a file so that a reader (or a later run) finds either the old file or the whole new
// one, never a part: the bytes go to a temporary file beside the target, are flushed to disk
// (fsync), and the temporary is renamed over the target; the folder is synced as well.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

namespace vqgrasp {

/// `write` fills the stream of the temporary file. FileError naming `path` when it cannot be
/// created, written, synced or moved into place; the old file is then untouched and the temporary
/// removed. An exception thrown by `write` also removes the temporary and propagates.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write);

/// write_atomically of a text.
void write_text_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace vqgrasp
