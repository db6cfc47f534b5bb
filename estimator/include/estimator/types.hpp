#pragma once
// Vocabulary shared by every part of the estimator.
//
// Conventions (ISO 8855, as in docs/can_interface.md 1): body axes x forward, y left, z up; yaw rate and
// steer angle positive counter-clockwise. Tyre forces are in the wheel frame: Fx forward, Fy to the left.
// Longitudinal slip kappa is positive when driving, (omega*R - v_cx) / |v_cx| (MF convention). Slip
// angle alpha is defined so that alpha > 0 produces Fy > 0 (docs/method.md section 5).

#include <array>
#include <cstddef>
#include <cstdint>

namespace mu::est {

enum Wheel : std::size_t { kFrontLeft = 0, kFrontRight = 1, kRearLeft = 2, kRearRight = 3 };
inline constexpr std::size_t kNumWheels = 4;

// The friction filter's state: mu_x FL FR RL RR, then mu_y FL FR RL RR.
inline constexpr int kFrictionStates = 2 * static_cast<int>(kNumWheels);
// The friction filter's whole state: the eight coefficients, then the errors of the pre-estimated v_x
// and v_y. The slips that the coefficients are inferred from depend on those velocities, so they are
// estimated jointly with the coefficients instead of being taken as exact.
inline constexpr int kLongVelocityErrorIndex = kFrictionStates;
inline constexpr int kLatVelocityErrorIndex = kFrictionStates + 1;
inline constexpr int kFilterStates = kFrictionStates + 2;

template <typename Scalar>
using PerWheel = std::array<Scalar, kNumWheels>;

constexpr bool is_front(std::size_t wheel) { return wheel == kFrontLeft || wheel == kFrontRight; }
constexpr bool is_left(std::size_t wheel) { return wheel == kFrontLeft || wheel == kRearLeft; }

}  // namespace mu::est
