// The simulator's own distributions: exact against their definitions over the standard engine, and
// statistically against the distributions they claim.

#include "sensors/random_source.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>

namespace mu::sim {
namespace {

TEST(RandomSource, EngineIsTheStandardMt19937_64) {
  // [rand.predef]: the 10000th consecutive output of a default-constructed mt19937_64 (seed 5489).
  RandomSource source(5489U);
  std::uint64_t value = 0;
  for (int i = 0; i < 10000; ++i) {
    value = source.next_u64();
  }
  EXPECT_EQ(value, 9981545732273789042ULL);
}

TEST(RandomSource, Uniform01IsTheTop53BitsOfOneOutput) {
  RandomSource source(42U);
  std::mt19937_64 oracle(42U);
  for (int i = 0; i < 1000; ++i) {
    const double expected = std::ldexp(static_cast<double>(oracle() >> 11U), -53);
    ASSERT_EQ(source.uniform01(), expected);
  }
}

TEST(RandomSource, StandardNormalIsBoxMullerOverTheUniforms) {
  RandomSource source(7U);
  std::mt19937_64 oracle(7U);
  for (int i = 0; i < 100; ++i) {
    const double u1 = std::ldexp(static_cast<double>(oracle() >> 11U), -53);
    const double u2 = std::ldexp(static_cast<double>(oracle() >> 11U), -53);
    const double radius = std::sqrt(-2.0 * std::log(1.0 - u1));
    const double angle = 6.283185307179586 * u2;
    ASSERT_NEAR(source.standard_normal(), radius * std::cos(angle), 1e-12);
    ASSERT_NEAR(source.standard_normal(), radius * std::sin(angle), 1e-12);
  }
}

TEST(RandomSource, StandardNormalHasTheNormalMoments) {
  RandomSource source(2024U);
  constexpr int kSamples = 200000;
  double sum = 0.0;
  double sum_squares = 0.0;
  int within_one_sigma = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double x = source.standard_normal();
    sum += x;
    sum_squares += x * x;
    within_one_sigma += std::fabs(x) < 1.0 ? 1 : 0;
  }
  const double mean = sum / kSamples;
  const double variance = sum_squares / kSamples - mean * mean;
  // Five standard errors: 1/sqrt(n) = 0.0022 for the mean, sqrt(2/n) = 0.0032 for the variance.
  EXPECT_NEAR(mean, 0.0, 0.011);
  EXPECT_NEAR(variance, 1.0, 0.016);
  // P(|x| < 1) = erf(1/sqrt 2) = 0.682689; binomial standard error 0.00104.
  EXPECT_NEAR(static_cast<double>(within_one_sigma) / kSamples, 0.682689, 0.0052);
}

TEST(RandomSource, NormalScalesAndShifts) {
  RandomSource a(3U);
  RandomSource b(3U);
  for (int i = 0; i < 100; ++i) {
    ASSERT_NEAR(a.normal(10.0, 0.5), 10.0 + 0.5 * b.standard_normal(), 1e-12);
  }
}

TEST(RandomSource, BelowIsUniformOverItsRange) {
  RandomSource source(11U);
  constexpr int kSamples = 70000;
  std::array<int, 7> counts{};
  for (int i = 0; i < kSamples; ++i) {
    const std::uint64_t value = source.below(7U);
    ASSERT_LT(value, 7U);
    ++counts[value];
  }
  // Chi-square with 6 degrees of freedom: P(chi2 > 22.46) = 0.001.
  double chi2 = 0.0;
  const double expected = kSamples / 7.0;
  for (const int count : counts) {
    chi2 += (count - expected) * (count - expected) / expected;
  }
  EXPECT_LT(chi2, 22.46);
  EXPECT_EQ(source.below(1U), 0U);
  EXPECT_EQ(source.below(0U), 0U);
}

TEST(RandomSource, ChanceHonoursItsProbability) {
  RandomSource source(5U);
  int hits = 0;
  constexpr int kSamples = 100000;
  for (int i = 0; i < kSamples; ++i) {
    hits += source.chance(0.25) ? 1 : 0;
  }
  // Binomial standard error sqrt(0.25 * 0.75 / n) = 0.00137.
  EXPECT_NEAR(static_cast<double>(hits) / kSamples, 0.25, 0.007);
  EXPECT_FALSE(source.chance(0.0));
  EXPECT_TRUE(source.chance(1.0));
}

TEST(RandomSource, StreamsOfOneRunAreIndependentAndReproducible) {
  EXPECT_NE(stream_seed(1U, RandomStream::kSensorNoise), stream_seed(1U, RandomStream::kFrameJitter));
  EXPECT_NE(stream_seed(1U, RandomStream::kSensorNoise), stream_seed(2U, RandomStream::kSensorNoise));
  RandomSource first(99U, RandomStream::kFaultDecisions);
  RandomSource again(99U, RandomStream::kFaultDecisions);
  RandomSource other(99U, RandomStream::kFloodPayload);
  const std::uint64_t value = first.next_u64();
  EXPECT_EQ(value, again.next_u64());
  EXPECT_NE(value, other.next_u64());
}

}  // namespace
}  // namespace mu::sim
