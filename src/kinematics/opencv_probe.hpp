// Private helper: reading a file with OpenCV's FileStorage in a helper process first, so that a
// file on which OpenCV's reader hangs or aborts is refused instead of taking this process down.
#pragma once

#include <string>

namespace vqgrasp::kinematics::detail {

/// Has OpenCV read `path` in a helper process. Throws FileError naming the file if the helper
/// dies while reading it (an abort, a crash) or is still reading after a quarter of a second of
/// processor time or ten seconds of wall time (it is then killed). The helper is forked at the
/// first call and serves every later one, so a file costs a round trip, not a fork; it is replaced
/// after it dies, and it exits when this process closes its end (at exit, or when killed). Returns
/// without checking when no process can be made. Thread-safe; a forked copy of this process starts
/// a helper of its own.
void probe_with_opencv(const std::string& path);

}  // namespace vqgrasp::kinematics::detail
