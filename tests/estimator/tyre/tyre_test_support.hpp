#pragma once
// Shared helpers of the tyre-side tests: one test body instantiated for float and double, and a 1-D
// maximiser that does not share code with the estimator's own peak computations.

#include <gtest/gtest.h>

#include <cstddef>

// Defines tyre.<Name>Float and tyre.<Name>Double, both running the body that follows with Scalar bound.
#define TYRE_SCALAR_TEST(Name)                       \
  template <typename Scalar>                         \
  void Name##Body();                                 \
  TEST(tyre, Name##Float) { Name##Body<float>(); }   \
  TEST(tyre, Name##Double) { Name##Body<double>(); } \
  template <typename Scalar>                         \
  void Name##Body()

namespace mu::est::test {

// gtest compares in double; the explicit widening keeps -Wdouble-promotion quiet.
template <typename Scalar>
double wide(Scalar x) {
  return static_cast<double>(x);
}

inline constexpr double kPi = 3.14159265358979323846;
inline double deg(double degrees) { return degrees * kPi / 180.0; }
inline double to_deg(double radians) { return radians * 180.0 / kPi; }

struct Maximum {
  double x;
  double value;
};

// Maximum of f on [lo, hi]: a dense scan finds the bracket, golden-section search refines it. f is
// evaluated in Scalar (the arithmetic under test) and compared in double.
template <typename Scalar, typename F>
Maximum maximise(F f, double lo, double hi, std::size_t grid = 4000) {
  const auto eval = [&f](double x) { return wide(f(static_cast<Scalar>(x))); };
  const double step = (hi - lo) / static_cast<double>(grid);
  std::size_t best = 0;
  double best_value = eval(lo);
  for (std::size_t i = 1; i <= grid; ++i) {
    const double value = eval(lo + step * static_cast<double>(i));
    if (value > best_value) {
      best_value = value;
      best = i;
    }
  }
  double a = lo + step * (static_cast<double>(best) - 1.0);
  double b = lo + step * (static_cast<double>(best) + 1.0);
  a = a < lo ? lo : a;
  b = b > hi ? hi : b;
  constexpr double kInvPhi = 0.6180339887498949;
  for (int i = 0; i < 80; ++i) {
    const double x1 = b - kInvPhi * (b - a);
    const double x2 = a + kInvPhi * (b - a);
    if (eval(x1) < eval(x2)) {
      a = x1;
    } else {
      b = x2;
    }
  }
  const double x = 0.5 * (a + b);
  const double value = eval(x);
  return value >= best_value ? Maximum{x, value} : Maximum{lo + step * static_cast<double>(best), best_value};
}

}  // namespace mu::est::test
