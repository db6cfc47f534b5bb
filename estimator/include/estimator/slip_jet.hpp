#pragma once
// Forward-mode differentiation in the two slips: a value carried together with its partial derivatives
// in kappa and alpha (a "jet", as in Ceres' automatic differentiation). The tyre models evaluate their
// formula once on jets and return the forces and their slopes exactly, where forward differences would
// cost two more evaluations of the whole formula and lose half the digits of a float.
//
// Only what the tyre formulas use is defined: arithmetic with jets and plain scalars, ordering by value,
// and the math functions of scalar_math.hpp through the chain rule. Where a function has a kink
// (abs, min, max) the derivative is that of the branch taken, as for any one-sided model slope.

#include "estimator/scalar_math.hpp"

namespace mu::est {

template <typename Scalar>
struct SlipJet {
  Scalar value = Scalar(0);
  Scalar d_kappa = Scalar(0);  // d value / d kappa
  Scalar d_alpha = Scalar(0);  // d value / d alpha [1/rad]

  constexpr SlipJet() = default;
  // A constant: both derivatives zero. Implicit, so constants mix with jets as they do with scalars.
  constexpr SlipJet(Scalar constant) : value(constant) {}  // NOLINT(google-explicit-constructor)
  constexpr SlipJet(Scalar v, Scalar dk, Scalar da) : value(v), d_kappa(dk), d_alpha(da) {}

  static constexpr SlipJet kappa(Scalar v) { return {v, Scalar(1), Scalar(0)}; }
  static constexpr SlipJet alpha(Scalar v) { return {v, Scalar(0), Scalar(1)}; }

  // The jet of f(value) given f and f' at value.
  constexpr SlipJet chain(Scalar f, Scalar slope) const { return {f, slope * d_kappa, slope * d_alpha}; }
};

template <typename Scalar>
constexpr SlipJet<Scalar> operator-(const SlipJet<Scalar>& a) {
  return {-a.value, -a.d_kappa, -a.d_alpha};
}
template <typename Scalar>
constexpr SlipJet<Scalar> operator+(const SlipJet<Scalar>& a, const SlipJet<Scalar>& b) {
  return {a.value + b.value, a.d_kappa + b.d_kappa, a.d_alpha + b.d_alpha};
}
template <typename Scalar>
constexpr SlipJet<Scalar> operator-(const SlipJet<Scalar>& a, const SlipJet<Scalar>& b) {
  return {a.value - b.value, a.d_kappa - b.d_kappa, a.d_alpha - b.d_alpha};
}
template <typename Scalar>
constexpr SlipJet<Scalar> operator*(const SlipJet<Scalar>& a, const SlipJet<Scalar>& b) {
  return {a.value * b.value, a.d_kappa * b.value + a.value * b.d_kappa,
          a.d_alpha * b.value + a.value * b.d_alpha};
}
template <typename Scalar>
constexpr SlipJet<Scalar> operator/(const SlipJet<Scalar>& a, const SlipJet<Scalar>& b) {
  const Scalar q = a.value / b.value;
  return {q, (a.d_kappa - q * b.d_kappa) / b.value, (a.d_alpha - q * b.d_alpha) / b.value};
}
// Jet with plain scalar: the scalar is a constant (cheaper than promoting it).
template <typename Scalar>
constexpr SlipJet<Scalar> operator+(const SlipJet<Scalar>& a, Scalar b) {
  return {a.value + b, a.d_kappa, a.d_alpha};
}
template <typename Scalar>
constexpr SlipJet<Scalar> operator+(Scalar a, const SlipJet<Scalar>& b) {
  return b + a;
}
template <typename Scalar>
constexpr SlipJet<Scalar> operator-(const SlipJet<Scalar>& a, Scalar b) {
  return {a.value - b, a.d_kappa, a.d_alpha};
}
template <typename Scalar>
constexpr SlipJet<Scalar> operator-(Scalar a, const SlipJet<Scalar>& b) {
  return {a - b.value, -b.d_kappa, -b.d_alpha};
}
template <typename Scalar>
constexpr SlipJet<Scalar> operator*(const SlipJet<Scalar>& a, Scalar b) {
  return {a.value * b, a.d_kappa * b, a.d_alpha * b};
}
template <typename Scalar>
constexpr SlipJet<Scalar> operator*(Scalar a, const SlipJet<Scalar>& b) {
  return b * a;
}
template <typename Scalar>
constexpr SlipJet<Scalar> operator/(const SlipJet<Scalar>& a, Scalar b) {
  return {a.value / b, a.d_kappa / b, a.d_alpha / b};
}
template <typename Scalar>
constexpr bool operator<(const SlipJet<Scalar>& a, const SlipJet<Scalar>& b) {
  return a.value < b.value;
}

// The value of a plain scalar or of a jet, for decisions that only look at the value.
template <typename Scalar>
constexpr Scalar value_of(Scalar x) {
  return x;
}
template <typename Scalar>
constexpr Scalar value_of(const SlipJet<Scalar>& x) {
  return x.value;
}

namespace math {

template <typename Scalar>
SlipJet<Scalar> sqrt(const SlipJet<Scalar>& x) {
  const Scalar root = sqrt(x.value);
  return x.chain(root, Scalar(0.5) / root);
}
template <typename Scalar>
SlipJet<Scalar> sin(const SlipJet<Scalar>& x) {
  return x.chain(sin(x.value), cos(x.value));
}
template <typename Scalar>
SlipJet<Scalar> cos(const SlipJet<Scalar>& x) {
  return x.chain(cos(x.value), -sin(x.value));
}
template <typename Scalar>
SlipJet<Scalar> atan(const SlipJet<Scalar>& x) {
  return x.chain(atan(x.value), Scalar(1) / (Scalar(1) + x.value * x.value));
}
template <typename Scalar>
SlipJet<Scalar> atan2(const SlipJet<Scalar>& y, const SlipJet<Scalar>& x) {
  const Scalar r2 = x.value * x.value + y.value * y.value;
  return {atan2(y.value, x.value), (x.value * y.d_kappa - y.value * x.d_kappa) / r2,
          (x.value * y.d_alpha - y.value * x.d_alpha) / r2};
}
template <typename Scalar>
SlipJet<Scalar> abs(const SlipJet<Scalar>& x) {
  return x.value < Scalar(0) ? -x : x;
}

}  // namespace math
}  // namespace mu::est
