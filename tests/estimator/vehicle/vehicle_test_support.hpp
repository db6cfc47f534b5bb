#pragma once
// Shared helpers of the vehicle tests: every test body is a template run for float and double, and
// the reference numbers come from closed forms written here independently of the code under test.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "estimator/vehicle_model.hpp"

// Test names are "vehicle.<name>_float" and "vehicle.<name>_double".
#define VEHICLE_TEST_FLOAT_AND_DOUBLE(name)      \
  TEST(vehicle, name##_float) { name<float>(); } \
  TEST(vehicle, name##_double) { name<double>(); }

namespace mu::est::test {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Tolerance that depends on the precision under test.
template <typename Scalar>
double tolerance(double for_double, double for_float) {
  return sizeof(Scalar) == sizeof(float) ? for_float : for_double;
}

template <typename Scalar>
Scalar s(double value) {
  return static_cast<Scalar>(value);
}

// Reference parameters in double, equal to VehicleParams' defaults (checked by a test).
struct ReferenceCar {
  double m = 1412.0;
  double iz = 1536.7;
  double a = 1.015;
  double b = 1.895;
  double tf = 1.55;
  double tr = 1.55;
  double h = 0.54;
  double cf = 121000.0;
  double cr = 92500.0;
  double length() const { return a + b; }
};

// Linear single-track steady state for a given speed and road-wheel steer angle (textbook bicycle
// model, e.g. Rajamani ch. 2; small angles): solves
//   m vx r = Cf af + Cr ar,  0 = a Cf af - b Cr ar,  af = d - (vy + a r)/vx,  ar = -(vy - b r)/vx
// for (vy, r) by Cramer's rule.
struct SingleTrackSteadyState {
  double vy = 0.0;
  double yaw_rate = 0.0;
  double lat_accel = 0.0;
  double alpha_front = 0.0;
  double alpha_rear = 0.0;
};

inline SingleTrackSteadyState single_track_steady_state(const ReferenceCar& car, double vx, double steer) {
  const double a11 = (car.cf + car.cr) / vx;
  const double a12 = car.m * vx + (car.a * car.cf - car.b * car.cr) / vx;
  const double a21 = (car.a * car.cf - car.b * car.cr) / vx;
  const double a22 = (car.a * car.a * car.cf + car.b * car.b * car.cr) / vx;
  const double r1 = car.cf * steer;
  const double r2 = car.a * car.cf * steer;
  const double det = a11 * a22 - a12 * a21;
  SingleTrackSteadyState state;
  state.vy = (r1 * a22 - a12 * r2) / det;
  state.yaw_rate = (a11 * r2 - r1 * a21) / det;
  state.lat_accel = vx * state.yaw_rate;
  state.alpha_front = steer - (state.vy + car.a * state.yaw_rate) / vx;
  state.alpha_rear = -(state.vy - car.b * state.yaw_rate) / vx;
  return state;
}

// Longitudinal velocity of each wheel centre along its own heading, written out per wheel as in
// docs/method.md section 5 (FL, FR, RL, RR).
inline double wheel_heading_speed(const ReferenceCar& car, int wheel, double vx, double vy, double r,
                                  double steer) {
  switch (wheel) {
    case 0:
      return (vx - 0.5 * car.tf * r) * std::cos(steer) + (vy + car.a * r) * std::sin(steer);
    case 1:
      return (vx + 0.5 * car.tf * r) * std::cos(steer) + (vy + car.a * r) * std::sin(steer);
    case 2:
      return vx - 0.5 * car.tr * r;
    default:
      return vx + 0.5 * car.tr * r;
  }
}

// CAN resolution of WhlSpd_xx: 0.01 km/h.
inline double quantise_wheel_speed(double speed) {
  const double step = 0.01 / 3.6;
  return std::round(speed / step) * step;
}

// Deterministic uniform noise in [-amplitude, amplitude] (xorshift32), so every run sees the same data.
class Noise {
 public:
  explicit Noise(std::uint32_t seed) : state_(seed) {}
  double next(double amplitude) {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 17;
    state_ ^= state_ << 5;
    return amplitude * (2.0 * static_cast<double>(state_) / 4294967295.0 - 1.0);
  }

 private:
  std::uint32_t state_;
};

}  // namespace mu::est::test
