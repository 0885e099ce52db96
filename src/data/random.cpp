// SplitMix64 and the transforms built on it.
#include "vqgrasp/data/random.hpp"

#include <cmath>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace {
std::uint64_t splitmix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;
}  // namespace

std::uint64_t Rng::derive(std::uint64_t seed, std::uint64_t index) {
  return splitmix(splitmix(seed + kGolden) ^ (index * kGolden + 0x632be59bd9b4e019ULL));
}

std::uint64_t Rng::next() { return splitmix(state_ += kGolden); }

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

std::uint64_t Rng::below(std::uint64_t n) {
  if (n == 0) throw ValueError("Rng::below: n must be positive");
  const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);  // reject the tail
  std::uint64_t v = next();
  while (v >= limit) v = next();
  return v % n;
}

int Rng::integer(int lo, int hi) {
  if (hi < lo) throw ValueError("Rng::integer: empty range");
  return lo + static_cast<int>(below(static_cast<std::uint64_t>(hi - lo) + 1));
}

double Rng::normal() {
  const double u = 1.0 - uniform();  // (0, 1]
  const double v = uniform();
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * 3.14159265358979323846 * v);
}

}  // namespace vqgrasp::data
