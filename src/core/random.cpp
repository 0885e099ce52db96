// xoshiro256** (Blackman and Vigna) with SplitMix64 seeding, and the transforms built on it.
#include "vqgrasp/core/random.hpp"

#include <cmath>

#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp {
namespace {
std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
std::uint64_t rotl(std::uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}
}  // namespace

Generator::Generator(std::uint64_t seed) {
  for (auto& word : state_) word = splitmix64(seed);
}

Generator::State Generator::state() const {
  return {{state_[0], state_[1], state_[2], state_[3]}, has_spare_normal_, spare_normal_};
}

void Generator::set_state(const State& state) {
  if (state.words == std::array<std::uint64_t, 4>{})
    throw ValueError("Generator::set_state: an all-zero state never leaves zero");
  for (int i = 0; i < 4; ++i) state_[i] = state.words[static_cast<std::size_t>(i)];
  has_spare_normal_ = state.has_spare_normal;
  spare_normal_ = state.spare_normal;
}

std::uint64_t Generator::next_u64() {
  const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
  const std::uint64_t t = state_[1] << 17;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = rotl(state_[3], 45);
  return result;
}

float Generator::uniform() {
  return static_cast<float>(next_u64() >> 40) * 0x1.0p-24f;
}

float Generator::uniform(float low, float high) {
  return low + (high - low) * uniform();
}

double Generator::uniform_double() {
  return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
}

std::uint64_t Generator::uniform_int(std::uint64_t n) {
  if (n == 0) throw ValueError("Generator::uniform_int: n must be positive");
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t x;
  do x = next_u64();
  while (x >= limit);
  return x % n;
}

double Generator::normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  const double u1 = 1.0 - uniform_double();  // (0, 1]
  const double u2 = uniform_double();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * kPi * u2;
  spare_normal_ = radius * std::sin(angle);
  has_spare_normal_ = true;
  return radius * std::cos(angle);
}

}  // namespace vqgrasp
