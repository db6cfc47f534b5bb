#pragma once
// The float elementary functions of the estimator, written out so that every build computes the same
// bits. The C libraries differ (glibc on the host, newlib on the target), and a last-bit difference
// becomes a different decision wherever a value sits at a threshold (NIS gate, excitation, status): the
// replay on the target would then not reproduce the host. With these and -ffp-contract=off
// (toolchain/ProjectOptions.cmake) the float step is the same IEEE operations on both. They are also
// shorter than newlib's on a Cortex-M4F, which matters for the cost budget (the tyre model calls them
// about 130 times per step).
//
// Polynomials and argument reductions: S. L. Moshier, "Methods and Programs for Mathematical Functions"
// (Prentice-Hall, 1989), the single-precision Cephes set (sinf, cosf, atanf, expf). Domain: every finite
// float for atan and exp, |x| <= 8192 for sin and cos (beyond it, and for non-finite inputs, the
// library function is used: the estimator's angles never come near). Measured accuracy against the
// double library functions: tests/estimator/tyre/float_math_test.cpp.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace mu::est::math::single {

inline constexpr float kPi = 3.14159265358979323846f;

// Odd polynomial for atan on |a| <= tan(pi/8).
inline float atan_kernel(float a) {
  const float z = a * a;
  return (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f) * z *
             a +
         a;
}

inline float atan(float x) {
  if (!(x == x)) {
    return x;  // NaN
  }
  float a = std::fabs(x);
  float base = 0.0f;
  if (a > 2.414213562373095f) {  // tan(3 pi / 8): atan a = pi/2 - atan(1/a)
    base = 0.5f * kPi;
    a = -1.0f / a;
  } else if (a > 0.4142135623730950f) {  // tan(pi / 8): atan a = pi/4 + atan((a-1)/(a+1))
    base = 0.25f * kPi;
    a = (a - 1.0f) / (a + 1.0f);
  }
  const float result = base + atan_kernel(a);
  return x < 0.0f ? -result : result;
}

// Finite inputs; an infinite one goes to the library (the estimator rejects non-finite inputs earlier).
inline float atan2(float y, float x) {
  if (!std::isfinite(x) || !std::isfinite(y)) {
    return std::atan2(y, x);
  }
  if (x > 0.0f) {
    return atan(y / x);
  }
  if (x < 0.0f) {
    return y < 0.0f ? atan(y / x) - kPi : atan(y / x) + kPi;
  }
  if (y == 0.0f) {
    return y;
  }
  return y > 0.0f ? 0.5f * kPi : -0.5f * kPi;
}

// x reduced to r in [-pi/4, pi/4] with x = octant * pi/4 + r (pi/4 split in three parts, exact products).
struct OctantReduction {
  float r;
  unsigned octant;  // 0..7
};

inline OctantReduction reduce_octant(float a) {
  unsigned j = static_cast<unsigned>(a * 1.27323954473516f);  // 4 / pi
  j += j & 1u;
  const float y = static_cast<float>(j);
  const float r = ((a - y * 0.78515625f) - y * 2.4187564849853515625e-4f) - y * 3.77489497744594108e-8f;
  return {r, j & 7u};
}

inline float sin_kernel(float r) {
  const float z = r * r;
  return ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f) * z * r + r;
}

inline float cos_kernel(float r) {
  const float z = r * r;
  return ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f) * z * z -
         0.5f * z + 1.0f;
}

inline constexpr float kMaxReducedArgument = 8192.0f;

inline float sin(float x) {
  const float a = std::fabs(x);
  if (!(a <= kMaxReducedArgument)) {
    return std::sin(x);
  }
  OctantReduction q = reduce_octant(a);
  bool negative = x < 0.0f;
  if (q.octant > 3u) {
    negative = !negative;
    q.octant -= 4u;
  }
  const float y = (q.octant == 1u || q.octant == 2u) ? cos_kernel(q.r) : sin_kernel(q.r);
  return negative ? -y : y;
}

inline float cos(float x) {
  const float a = std::fabs(x);
  if (!(a <= kMaxReducedArgument)) {
    return std::cos(x);
  }
  OctantReduction q = reduce_octant(a);
  bool negative = false;
  if (q.octant > 3u) {
    negative = true;
    q.octant -= 4u;
  }
  if (q.octant > 1u) {
    negative = !negative;
  }
  const float y = (q.octant == 1u || q.octant == 2u) ? sin_kernel(q.r) : cos_kernel(q.r);
  return negative ? -y : y;
}

// 2^n for a normal result, built from its bits (exact).
inline float power_of_two(int n) {
  const std::uint32_t bits = static_cast<std::uint32_t>(n + 127) << 23;
  float result = 0.0f;
  std::memcpy(&result, &bits, sizeof result);
  return result;
}

inline float exp(float x) {
  if (!(x == x)) {
    return x;  // NaN
  }
  if (x > 88.72283905206835f) {  // ln(FLT_MAX)
    return std::numeric_limits<float>::infinity();
  }
  if (x < -103.972084f) {  // below half the smallest subnormal
    return 0.0f;
  }
  // x = n ln 2 + r, |r| <= ln2 / 2, ln 2 split in two parts so n * ln2_high is exact.
  const float n = std::floor(x * 1.44269504088896341f + 0.5f);
  const float r = (x - n * 0.693359375f) - n * -2.12194440e-4f;
  const float p =
      (((((1.9875691500e-4f * r + 1.3981999507e-3f) * r + 8.3334519073e-3f) * r + 4.1665795894e-2f) * r +
        1.6666665459e-1f) *
           r +
       5.0000001201e-1f) *
          r * r +
      r + 1.0f;
  const int exponent = static_cast<int>(n);
  if (exponent >= -126 && exponent <= 127) {
    return p * power_of_two(exponent);
  }
  return std::ldexp(p, exponent);  // subnormal result, or the top binade: still exact scaling
}

}  // namespace mu::est::math::single
