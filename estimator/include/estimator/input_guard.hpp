#pragma once
// Plausibility checks on the conditioned inputs before they reach the motion pre-estimation and the
// filter (docs/background.md 8.3): a value that is not finite, outside its physical range, jumps further in
// one step than the car can, or stays bit-identical for a long time while driving is marked invalid for
// this step. The firmware's RX monitors have already removed bad frames; this catches bad content
// (a stuck sensor, a spike) that a correct frame can still carry.

#include <cstdint>

#include "estimator/calibration.hpp"
#include "estimator/scalar_math.hpp"
#include "estimator/types.hpp"
#include "estimator/wheel_kinematics.hpp"

namespace mu::est {

// One signal's memory: the last accepted value and how long it has not changed.
template <typename Scalar>
class SignalGuard {
 public:
  // Returns the input with `valid` cleared when it fails a check. `check_frozen` is false at low speed,
  // where a constant value is normal (standstill).
  Measured<Scalar> check(const Measured<Scalar>& input, Scalar max_abs, Scalar max_step,
                         std::uint32_t frozen_steps, bool check_frozen) {
    Measured<Scalar> output = input;
    if (!input.valid) {
      has_previous_ = false;
      return output;
    }
    const bool in_range = math::is_finite(input.value) && math::abs(input.value) <= max_abs;
    if (!in_range) {
      output.valid = false;
      return output;
    }
    const bool jumped = has_previous_ && math::abs(input.value - previous_) > max_step;
    unchanged_steps_ = (has_previous_ && input.value == previous_) ? unchanged_steps_ + 1u : 0u;
    previous_ = input.value;
    has_previous_ = true;
    const bool frozen = check_frozen && unchanged_steps_ >= frozen_steps;
    output.valid = !jumped && !frozen;
    return output;
  }

 private:
  Scalar previous_ = Scalar(0);
  std::uint32_t unchanged_steps_ = 0;
  bool has_previous_ = false;
};

// The signals the estimator needs, as the firmware's conditioning hands them over (SI units, body axes).
template <typename Scalar>
struct EstimatorInputs {
  PerWheel<Measured<Scalar>> wheel_speed{};   // circumferential, signed by direction [m/s]
  Measured<Scalar> long_accel{};              // a_x, specific force at the CG [m/s^2]
  Measured<Scalar> lat_accel{};               // a_y [m/s^2]
  Measured<Scalar> yaw_rate{};                // r [rad/s]
  Measured<Scalar> steering_wheel_angle{};    // [rad], positive to the left
  PerWheel<Measured<Scalar>> wheel_torque{};  // optional PT_WheelTorques: net drive minus brake [Nm]
  Measured<Scalar> ins_lat_velocity{};        // optional INS_Vy [m/s]
  Scalar dt = Scalar(0);                      // time since the previous step [s]
};

// Which inputs failed a plausibility check this step, one bit each.
enum class InputFault : std::uint16_t {
  kWheelSpeedFL = 1u << 0,
  kWheelSpeedFR = 1u << 1,
  kWheelSpeedRL = 1u << 2,
  kWheelSpeedRR = 1u << 3,
  kLongAccel = 1u << 4,
  kLatAccel = 1u << 5,
  kYawRate = 1u << 6,
  kSteering = 1u << 7,
  kWheelTorque = 1u << 8,
  kInsVelocity = 1u << 9,
  kTimeStep = 1u << 10,
};

template <typename Scalar>
class InputGuard {
 public:
  explicit InputGuard(const InputLimits<Scalar>& limits) : limits_(limits) {}

  // `speed` is the latest reference speed estimate: it enables the frozen-value check while driving.
  EstimatorInputs<Scalar> check(const EstimatorInputs<Scalar>& in, Scalar speed) {
    faults_ = 0u;
    const bool moving = math::abs(speed) >= limits_.frozen_min_speed;
    EstimatorInputs<Scalar> out = in;
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      out.wheel_speed[wheel] = guard(wheel_speed_[wheel], in.wheel_speed[wheel], limits_.max_wheel_speed,
                                     limits_.max_wheel_speed_step, moving, wheel_bit(wheel));
      out.wheel_torque[wheel] =
          plain_range(in.wheel_torque[wheel], kMaxWheelTorque, InputFault::kWheelTorque);
    }
    out.long_accel = guard(long_accel_, in.long_accel, limits_.max_abs_accel, limits_.max_accel_step, moving,
                           InputFault::kLongAccel);
    out.lat_accel = guard(lat_accel_, in.lat_accel, limits_.max_abs_accel, limits_.max_accel_step, moving,
                          InputFault::kLatAccel);
    out.yaw_rate = guard(yaw_rate_, in.yaw_rate, limits_.max_abs_yaw_rate, limits_.max_yaw_rate_step, moving,
                         InputFault::kYawRate);
    // A steering wheel held still is normal on a straight road, so steering has no frozen check.
    out.steering_wheel_angle = guard(steering_, in.steering_wheel_angle, limits_.max_abs_steer,
                                     limits_.max_abs_steer, false, InputFault::kSteering);
    out.ins_lat_velocity =
        plain_range(in.ins_lat_velocity, limits_.max_wheel_speed, InputFault::kInsVelocity);
    if (!math::is_finite(in.dt) || !(in.dt > Scalar(0))) {
      faults_ |= static_cast<std::uint16_t>(InputFault::kTimeStep);
    }
    return out;
  }

  std::uint16_t faults() const { return faults_; }

 private:
  // PT_WheelTorques carries +-4094 Nm; anything beyond is a decoding or conditioning defect.
  static constexpr Scalar kMaxWheelTorque = Scalar(5000);

  static InputFault wheel_bit(std::size_t wheel) {
    return static_cast<InputFault>(static_cast<std::uint16_t>(InputFault::kWheelSpeedFL) << wheel);
  }

  Measured<Scalar> guard(SignalGuard<Scalar>& memory, const Measured<Scalar>& input, Scalar max_abs,
                         Scalar max_step, bool check_frozen, InputFault bit) {
    const Measured<Scalar> output =
        memory.check(input, max_abs, max_step, limits_.frozen_steps, check_frozen);
    note(input, output, bit);
    return output;
  }

  Measured<Scalar> plain_range(const Measured<Scalar>& input, Scalar max_abs, InputFault bit) {
    Measured<Scalar> output = input;
    output.valid = input.valid && math::is_finite(input.value) && math::abs(input.value) <= max_abs;
    note(input, output, bit);
    return output;
  }

  void note(const Measured<Scalar>& input, const Measured<Scalar>& output, InputFault bit) {
    if (input.valid && !output.valid) {
      faults_ |= static_cast<std::uint16_t>(bit);
    }
  }

  InputLimits<Scalar> limits_;
  PerWheel<SignalGuard<Scalar>> wheel_speed_{};
  SignalGuard<Scalar> long_accel_{};
  SignalGuard<Scalar> lat_accel_{};
  SignalGuard<Scalar> yaw_rate_{};
  SignalGuard<Scalar> steering_{};
  std::uint16_t faults_ = 0u;
};

}  // namespace mu::est
