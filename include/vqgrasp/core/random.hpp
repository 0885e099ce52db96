// A seeded random generator whose streams are identical on every platform and compiler:
// xoshiro256** seeded through SplitMix64, with its own uniform, integer and normal transforms
// (the std:: distributions differ between standard libraries).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace vqgrasp {

class Generator {
 public:
  /// Everything a generator's future draws depend on (saved to resume a training run).
  struct State {
    std::array<std::uint64_t, 4> words{};
    bool has_spare_normal = false;
    double spare_normal = 0.0;
  };

  explicit Generator(std::uint64_t seed = 0);

  State state() const;
  /// Continues from `state` (ValueError when its words are all zero: xoshiro's fixed point).
  void set_state(const State& state);

  std::uint64_t next_u64();
  /// Uniform in [0, 1) with 24 random bits (every float step of 2^-24).
  float uniform();
  /// Uniform in [low, high).
  float uniform(float low, float high);
  /// Uniform in [0, 1) with 53 random bits.
  double uniform_double();
  /// Uniform integer in [0, n), without modulo bias. Requires n > 0.
  std::uint64_t uniform_int(std::uint64_t n);
  /// Standard normal by the Box-Muller transform (computed in double).
  double normal();
  /// Fisher-Yates shuffle of `values`.
  template <typename T>
  void shuffle(std::vector<T>& values) {
    for (std::size_t i = values.size(); i > 1; --i) {
      const std::size_t j = static_cast<std::size_t>(uniform_int(i));
      std::swap(values[i - 1], values[j]);
    }
  }

 private:
  std::uint64_t state_[4];
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace vqgrasp
