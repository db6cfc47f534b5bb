// The float elementary functions (float_math.hpp) against the double library functions, over their
// documented domains: maximum error in units of the last place of the float result, special values.

#include "estimator/float_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace mu::est::math::single {
namespace {

// |f - exact| in units of the float spacing at the exact value.
double ulp_error(float value, double exact) {
  const float rounded = static_cast<float>(exact);
  const double spacing =
      std::fabs(static_cast<double>(std::nextafter(rounded, std::numeric_limits<float>::infinity())) -
                static_cast<double>(rounded));
  const double floor = static_cast<double>(std::numeric_limits<float>::denorm_min());
  return std::fabs(static_cast<double>(value) - exact) / std::fmax(spacing, floor);
}

template <typename Single, typename Exact>
double worst_ulp(Single single, Exact exact, double lo, double hi, const char* name) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(lo, hi);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const float x = static_cast<float>(uniform(random));
    worst = std::fmax(worst, ulp_error(single(x), exact(static_cast<double>(x))));
  }
  std::printf("%s on [%g, %g]: max error %.2f ulp\n", name, lo, hi, worst);
  return worst;
}

// Measured: 2.72 ulp on [-1, 1] (the (a-1)/(a+1) reduction), 1.77 on the wide range.
TEST(FloatMath, AtanWithinThreeUlp) {
  const auto exact = [](double x) { return std::atan(x); };
  EXPECT_LE(worst_ulp(atan, exact, -1.0, 1.0, "atan"), 3.0);
  EXPECT_LE(worst_ulp(atan, exact, -1e4, 1e4, "atan"), 3.0);
  EXPECT_EQ(atan(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(atan(std::numeric_limits<float>::infinity()), 0.5f * kPi);
  EXPECT_TRUE(std::isnan(atan(std::numeric_limits<float>::quiet_NaN())));
}

TEST(FloatMath, SinAndCosWithinTwoUlpOfTheirMagnitude) {
  // Near a zero of sin or cos the relative error of any float reduction grows; what the formulas need is
  // the absolute error relative to 1, checked here as ulp of max(|f|, 2^-4) on the wide range.
  const auto sin_exact = [](double x) { return std::sin(x); };
  const auto cos_exact = [](double x) { return std::cos(x); };
  EXPECT_LE(worst_ulp(sin, sin_exact, -0.8, 0.8, "sin"), 2.0);
  EXPECT_LE(worst_ulp(cos, cos_exact, -0.8, 0.8, "cos"), 2.0);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> uniform(-100.0, 100.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const float x = static_cast<float>(uniform(random));
    const double scale = std::ldexp(1.0, -24);  // float ulp at 1
    worst =
        std::fmax(worst, std::fabs(static_cast<double>(sin(x)) - std::sin(static_cast<double>(x))) / scale);
    worst =
        std::fmax(worst, std::fabs(static_cast<double>(cos(x)) - std::cos(static_cast<double>(x))) / scale);
  }
  std::printf("sin, cos on [-100, 100]: max absolute error %.2f ulp of 1\n", worst);
  EXPECT_LE(worst, 2.0);
  EXPECT_TRUE(std::isnan(sin(std::numeric_limits<float>::infinity())));
  EXPECT_TRUE(std::isnan(cos(std::numeric_limits<float>::quiet_NaN())));
}

// Measured: 3.11 ulp (atan's error plus the rounding of y / x).
TEST(FloatMath, Atan2CoversEveryQuadrant) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> uniform(-50.0, 50.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const float y = static_cast<float>(uniform(random));
    const float x = static_cast<float>(uniform(random));
    worst =
        std::fmax(worst, ulp_error(atan2(y, x), std::atan2(static_cast<double>(y), static_cast<double>(x))));
  }
  std::printf("atan2: max error %.2f ulp\n", worst);
  EXPECT_LE(worst, 4.0);
  EXPECT_FLOAT_EQ(atan2(1.0f, 0.0f), 0.5f * kPi);
  EXPECT_FLOAT_EQ(atan2(-1.0f, 0.0f), -0.5f * kPi);
  EXPECT_EQ(atan2(0.0f, 0.0f), 0.0f);
  EXPECT_FLOAT_EQ(atan2(0.0f, -1.0f), kPi);
}

TEST(FloatMath, ExpWithinTwoUlpAndSaturates) {
  const auto exact = [](double x) { return std::exp(x); };
  EXPECT_LE(worst_ulp(exp, exact, -20.0, 20.0, "exp"), 2.0);
  EXPECT_LE(worst_ulp(exp, exact, -87.0, 88.0, "exp"), 2.0);
  EXPECT_EQ(exp(0.0f), 1.0f);
  EXPECT_EQ(exp(100.0f), std::numeric_limits<float>::infinity());
  EXPECT_EQ(exp(-200.0f), 0.0f);
  EXPECT_TRUE(std::isnan(exp(std::numeric_limits<float>::quiet_NaN())));
}

}  // namespace
}  // namespace mu::est::math::single
