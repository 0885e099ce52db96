// Private: the seed of one random stream derived from a base seed and an index (an epoch, a
// position in an epoch, an image number), so results do not depend on which thread draws them.
#pragma once

#include <cstdint>

namespace vqgrasp::data::detail {

/// Distinct (seed, index) pairs give distinct, well-separated streams (the Generator mixes its
/// seed through SplitMix64).
inline std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed * 0x9e3779b97f4a7c15ULL + index + 1;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace vqgrasp::data::detail
