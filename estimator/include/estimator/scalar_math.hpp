#pragma once
// Elementary functions over the estimator's Scalar. Every estimator file calls these instead of
// std:: directly, so that a fixed-point Scalar later needs one specialisation point, and so that
// float code never silently promotes to double (std::exp(float) resolves to the float overload).

#include <cmath>
#include <limits>

#include "estimator/float_math.hpp"

namespace mu::est::math {

// A literal converted to Scalar at compile time. Both overloads exist so that neither a plain nor an
// L-suffixed literal is implicitly promoted or narrowed (clang warns on either under -Wdouble-promotion
// and -Wconversion).
template <typename Scalar>
constexpr Scalar lit(long double value) {
  return static_cast<Scalar>(value);
}
template <typename Scalar>
constexpr Scalar lit(double value) {
  return static_cast<Scalar>(value);
}

template <typename Scalar>
Scalar sqrt(Scalar x) {
  return std::sqrt(x);
}
template <typename Scalar>
Scalar exp(Scalar x) {
  return std::exp(x);
}
template <typename Scalar>
Scalar log(Scalar x) {
  return std::log(x);
}
template <typename Scalar>
Scalar sin(Scalar x) {
  return std::sin(x);
}
template <typename Scalar>
Scalar cos(Scalar x) {
  return std::cos(x);
}
template <typename Scalar>
Scalar atan(Scalar x) {
  return std::atan(x);
}
template <typename Scalar>
Scalar atan2(Scalar y, Scalar x) {
  return std::atan2(y, x);
}
// float: the project's own functions (float_math.hpp), the same bits on every build.
template <>
inline float exp<float>(float x) {
  return single::exp(x);
}
template <>
inline float sin<float>(float x) {
  return single::sin(x);
}
template <>
inline float cos<float>(float x) {
  return single::cos(x);
}
template <>
inline float atan<float>(float x) {
  return single::atan(x);
}
template <>
inline float atan2<float>(float y, float x) {
  return single::atan2(y, x);
}
template <typename Scalar>
Scalar abs(Scalar x) {
  return std::fabs(x);
}
template <typename Scalar>
Scalar pow(Scalar base, Scalar exponent) {
  return std::pow(base, exponent);
}
template <typename Scalar>
bool is_finite(Scalar x) {
  return std::isfinite(x);
}
template <typename Scalar>
constexpr Scalar min(Scalar a, Scalar b) {
  return b < a ? b : a;
}
template <typename Scalar>
constexpr Scalar max(Scalar a, Scalar b) {
  return a < b ? b : a;
}
template <typename Scalar>
constexpr Scalar clamp(Scalar x, Scalar lo, Scalar hi) {
  return x < lo ? lo : (hi < x ? hi : x);
}
template <typename Scalar>
constexpr Scalar sign(Scalar x) {
  return x < Scalar(0) ? Scalar(-1) : Scalar(1);
}
template <typename Scalar>
constexpr Scalar pi() {
  return static_cast<Scalar>(3.14159265358979323846L);
}
template <typename Scalar>
constexpr Scalar gravity() {
  return static_cast<Scalar>(9.80665L);
}

}  // namespace mu::est::math
