// A small seeded generator for data shuffling, augmentation and scene synthesis whose streams are
// the same on every platform and standard library (SplitMix64 with its own uniform, bounded and
// normal transforms; the std:: distributions differ between implementations).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace vqgrasp::data {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}

  /// A stream seed derived from a seed and an index (sample, epoch, ...), well mixed.
  static std::uint64_t derive(std::uint64_t seed, std::uint64_t index);

  std::uint64_t next();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n), without modulo bias. Requires n > 0.
  std::uint64_t below(std::uint64_t n);
  /// Uniform integer in [lo, hi] (inclusive).
  int integer(int lo, int hi);
  /// Standard normal (Box-Muller).
  double normal();

  /// Fisher-Yates shuffle driven by below().
  template <typename T>
  void shuffle(std::vector<T>& items) {
    for (std::size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[below(i)]);
  }

 private:
  std::uint64_t state_;
};

}  // namespace vqgrasp::data
