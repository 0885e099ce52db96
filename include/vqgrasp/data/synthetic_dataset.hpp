// The built-in default data: a synthetic dataset in the exact Cornell layout and file formats
// (folders 01, 02, ... of pcdNNNNr.png, cpos.txt, cneg.txt, d.tiff, ids from 0100, plus a z.txt
// object list), read back by the same reader. It is generated on first use into the cache folder
// (cache_dir(), keyed by generator version, seed and count), written to a temporary folder and
// renamed, so processes running in parallel never see half a dataset.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>

namespace vqgrasp::data {

/// Bumped whenever the scenes change, so stale caches are not reused.
inline constexpr int kSyntheticGeneratorVersion = 2;

struct SyntheticOptions {
  std::uint64_t seed = 1;
  int count = 400;  ///< images, 1 ... 9900
};

/// The shipped defaults (data/synthetic/default.json: seed and count).
SyntheticOptions default_synthetic_options();

/// Called with the number of images written so far (from one thread at a time).
using SyntheticProgress = std::function<void(int done)>;

/// Writes the dataset into `dir` through a temporary sibling folder renamed at the end. FileError
/// when `dir` exists already or cannot be written. Uses num_threads() threads; the files do not
/// depend on it.
void write_synthetic_dataset(const std::filesystem::path& dir, const SyntheticOptions& options,
                             const SyntheticProgress& progress = {});

/// cache_dir()/synthetic-cornell-v<version>-seed<seed>-n<count>, generated first when absent.
/// When another process finishes first, its copy is used and ours discarded.
std::filesystem::path synthetic_dataset(const SyntheticOptions& options,
                                        const SyntheticProgress& progress = {});

/// The built-in default data of every tool: synthetic_dataset(default_synthetic_options()),
/// with a progress line on stderr while it is first generated.
std::filesystem::path default_dataset();

}  // namespace vqgrasp::data
