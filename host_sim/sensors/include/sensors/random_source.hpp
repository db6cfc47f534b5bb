#pragma once
// Deterministic random numbers for the simulator's sensors, bus timing and fault injection.
//
// The distributions are written here instead of taken from <random>: libstdc++, libc++ and MSVC implement
// std::normal_distribution and std::uniform_real_distribution with different algorithms, so the same seed
// would give different logs on different toolchains. Only std::mt19937_64 itself is used, because its output
// sequence is fixed by the C++ standard ([rand.predef]: the 10000th output is 9981545732273789042).

#include <cstdint>
#include <random>

namespace mu::sim {

// Independent streams of one run. Each consumer draws from its own engine, so that (for example) adding a
// fault window to a scenario does not change the sensor noise of the frames around it.
enum class RandomStream : std::uint64_t {
  kSensorNoise = 1,
  kFrameJitter = 2,
  kFaultDecisions = 3,
  kFloodPayload = 4,
};

// Seed of one stream: the SplitMix64 finaliser (Steele, Lea & Flood, "Fast splittable pseudorandom number
// generators", OOPSLA 2014) over the run seed and the stream number, so that neighbouring run seeds and
// stream numbers give unrelated engine states.
std::uint64_t stream_seed(std::uint64_t run_seed, RandomStream stream);

class RandomSource {
 public:
  explicit RandomSource(std::uint64_t seed) : engine_(seed) {}
  RandomSource(std::uint64_t run_seed, RandomStream stream) : engine_(stream_seed(run_seed, stream)) {}

  std::uint64_t next_u64() { return engine_(); }

  // [0, 1) with 53 random bits: the top 53 bits of one engine output times 2^-53.
  double uniform01();
  // Uniform integer in [0, count), without the modulo bias (rejection of the incomplete last block).
  std::uint64_t below(std::uint64_t count);
  // True with probability p (p <= 0 never, p >= 1 always, without drawing in either case).
  bool chance(double probability);
  // Standard normal by the Box-Muller transform (Box & Muller, Ann. Math. Statist. 29, 1958); the second
  // value of each pair is kept for the next call.
  double standard_normal();
  double normal(double mean, double standard_deviation) {
    return mean + standard_deviation * standard_normal();
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace mu::sim
