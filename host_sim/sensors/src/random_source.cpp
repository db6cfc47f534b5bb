#include "sensors/random_source.hpp"

#include <cmath>
#include <limits>

namespace mu::sim {

namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr double kTwoToMinus53 = 1.0 / 9007199254740992.0;

std::uint64_t splitmix64_finalise(std::uint64_t z) {
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

}  // namespace

std::uint64_t stream_seed(std::uint64_t run_seed, RandomStream stream) {
  constexpr std::uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ULL;
  return splitmix64_finalise(run_seed + kGoldenGamma * static_cast<std::uint64_t>(stream));
}

double RandomSource::uniform01() { return static_cast<double>(engine_() >> 11U) * kTwoToMinus53; }

std::uint64_t RandomSource::below(std::uint64_t count) {
  if (count <= 1U) {
    return 0;
  }
  // Largest multiple of count that fits, so every residue is equally likely.
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % count;
  std::uint64_t value = engine_();
  while (value >= limit) {
    value = engine_();
  }
  return value % count;
}

bool RandomSource::chance(double probability) {
  if (probability <= 0.0) {
    return false;
  }
  if (probability >= 1.0) {
    return true;
  }
  return uniform01() < probability;
}

double RandomSource::standard_normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  // 1 - u lies in (0, 1], so the logarithm is finite.
  const double radius = std::sqrt(-2.0 * std::log(1.0 - uniform01()));
  const double angle = kTwoPi * uniform01();
  spare_normal_ = radius * std::sin(angle);
  has_spare_normal_ = true;
  return radius * std::cos(angle);
}

}  // namespace mu::sim
