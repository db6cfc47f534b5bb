#pragma once
// Plausibility checks on the conditioned inputs before they reach the motion pre-estimation and the
// filter (docs/background.md 8.3): a value that is not finite, outside its physical range, jumps further in
// one step than the car can (a wheel: until it reads the car's speed again), or stays bit-identical for
// a long time while driving is marked invalid for this step. The firmware's RX monitors have already removed
// bad frames; this catches bad content (a stuck sensor, a spike) that a correct frame can still carry.

#include <cstdint>

#include "estimator/calibration.hpp"
#include "estimator/scalar_math.hpp"
#include "estimator/types.hpp"
#include "estimator/wheel_kinematics.hpp"

namespace mu::est {

// What a signal should read according to the other signals (e.g. a wheel speed: the car's v_x), and how
// far from it a plausible reading may lie. Invalid when nothing independent predicts the signal.
template <typename Scalar>
struct Expectation {
  Scalar value = Scalar(0);
  Scalar band = Scalar(0);
  bool valid = false;
};

// One signal's memory: the last value, how long it has not changed, and whether a jump is still open.
template <typename Scalar>
class SignalGuard {
 public:
  // Returns the input with `valid` cleared when it fails a check. `check_frozen` is false at low speed,
  // where a constant value is normal (standstill). A jump further than max_step leaves the signal invalid
  // until it agrees with `expected` again: a sender that jumps to a wrong level and stays there (a wheel
  // at 300 km/h at 35 km/h) jumps once and then looks steady, so a step-to-step check alone would accept
  // it from the next sample on. Without an expectation the signal is accepted again from the next sample.
  Measured<Scalar> check(const Measured<Scalar>& input, Scalar max_abs, Scalar max_step,
                         std::uint32_t frozen_steps, bool check_frozen, const Expectation<Scalar>& expected) {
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
    if (jumped) {
      jump_open_ = true;
    } else if (jump_open_ && (!expected.valid || math::abs(input.value - expected.value) <= expected.band)) {
      jump_open_ = false;
    }
    unchanged_steps_ = (has_previous_ && input.value == previous_) ? unchanged_steps_ + 1u : 0u;
    previous_ = input.value;
    has_previous_ = true;
    const bool frozen = check_frozen && unchanged_steps_ >= frozen_steps;
    output.valid = !jump_open_ && !frozen;
    return output;
  }

 private:
  Scalar previous_ = Scalar(0);
  std::uint32_t unchanged_steps_ = 0;
  bool has_previous_ = false;
  bool jump_open_ = false;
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

// Persistent cross-checks for offsets that never jump, made on a straight road, where the car's motion is
// known without a model: the yaw rate reads a_y / v_x (a_y = r v_x + dv_y/dt, and dv_y/dt averages
// out), and INS_Vy reads about 0. A gyro offset of 0.1 rad/s reads as a 1 m/s^2 side force at 35 km/h;
// an INS mounted 1 deg off in yaw reads v_y 0.5 m/s at 30 m/s. In a turn neither check is made:
// cornering transients, a slide and braking in a turn part r from a_y / v_x by several times any
// useful limit (truth of the demo scenarios: up to 4x 0.05 rad/s over 0.5 s) while both sensors are
// right, and a v_y offset there reads as a softer road at both axles alike. A finding is held until a
// straight shows the signals consistent again. r and a_y cannot tell which one is wrong, so both are
// flagged; they share ESC_VehicleDynamics.
template <typename Scalar>
class StraightRoadCrossChecks {
 public:
  // The inputs after the per-signal checks; returns the InputFault bits of the inputs found inconsistent
  // and clears their valid flags in `in`.
  // `kinematic`: v_x is known and fast enough for a_y / v_x to mean something.
  std::uint16_t check(EstimatorInputs<Scalar>& in, Scalar speed, bool kinematic, Scalar dt) {
    const bool straight = kinematic && in.yaw_rate.valid && in.lat_accel.valid &&
                          math::abs(in.lat_accel.value) < kStraightLatAccel<Scalar> &&
                          in.steering_wheel_angle.valid &&
                          math::abs(in.steering_wheel_angle.value) < kStraightSteeringWheel<Scalar>;
    if (straight) {
      const Scalar blend = math::min(dt / kResidualTime<Scalar>, Scalar(1));
      yaw_.note(in.yaw_rate.value - in.lat_accel.value / speed, blend, kYawLimit<Scalar>,
                kYawRelease<Scalar>);
      if (in.ins_lat_velocity.valid) {
        ins_.note(in.ins_lat_velocity.value, blend, kInsLimit<Scalar>, kInsRelease<Scalar>);
      }
    }
    std::uint16_t faults = 0u;
    if (yaw_.inconsistent) {
      in.yaw_rate.valid = false;
      in.lat_accel.valid = false;
      faults |= static_cast<std::uint16_t>(InputFault::kYawRate) |
                static_cast<std::uint16_t>(InputFault::kLatAccel);
    }
    if (ins_.inconsistent && in.ins_lat_velocity.valid) {
      in.ins_lat_velocity.valid = false;
      faults |= static_cast<std::uint16_t>(InputFault::kInsVelocity);
    }
    return faults;
  }

 private:
  // A residual averaged over kResidualTime, inconsistent above its limit until it falls below its release.
  struct Residual {
    Scalar mean = Scalar(0);
    bool inconsistent = false;
    void note(Scalar value, Scalar blend, Scalar limit, Scalar release) {
      mean += blend * (value - mean);
      inconsistent = math::abs(mean) > (inconsistent ? release : limit);
    }
  };

  // Straight: |a_y| and the steering-wheel angle this small (0.15 rad: under 1 deg at the road wheel for
  // steering ratios of 12-20).
  template <typename S>
  static constexpr S kStraightLatAccel = static_cast<S>(0.5L);  // [m/s^2]
  template <typename S>
  static constexpr S kStraightSteeringWheel = static_cast<S>(0.15L);  // [rad]
  template <typename S>
  static constexpr S kResidualTime = static_cast<S>(0.5L);  // [s]
  // On the demo scenarios' straights the true residuals stay below 0.022 rad/s (split-mu braking yaws
  // the car) and 0.15 m/s (weaving on ice).
  template <typename S>
  static constexpr S kYawLimit = static_cast<S>(0.05L);  // [rad/s]
  template <typename S>
  static constexpr S kYawRelease = static_cast<S>(0.03L);  // [rad/s]
  template <typename S>
  static constexpr S kInsLimit = static_cast<S>(0.4L);  // [m/s]
  template <typename S>
  static constexpr S kInsRelease = static_cast<S>(0.25L);  // [m/s]

  Residual yaw_{};
  Residual ins_{};
};

template <typename Scalar>
class InputGuard {
 public:
  explicit InputGuard(const InputLimits<Scalar>& limits) : limits_(limits) {}

  // long_velocity and lat_velocity are the previous step's estimates: v_x enables the frozen-value check
  // while driving, and with v_y it tells what a wheel, the yaw rate, a_y and INS_Vy should read, so that
  // a signal that jumped is trusted again once it agrees with the car's motion.
  EstimatorInputs<Scalar> check(const EstimatorInputs<Scalar>& in, const Measured<Scalar>& long_velocity,
                                const Measured<Scalar>& lat_velocity) {
    faults_ = 0u;
    const Scalar speed = long_velocity.value;
    const bool moving = math::abs(speed) >= limits_.frozen_min_speed;
    const Expectation<Scalar> wheel_expected{speed, wheel_agreement_band(speed), long_velocity.valid};
    EstimatorInputs<Scalar> out = in;
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      out.wheel_speed[wheel] = guard(wheel_speed_[wheel], in.wheel_speed[wheel], limits_.max_wheel_speed,
                                     limits_.max_wheel_speed_step, moving, wheel_bit(wheel), wheel_expected);
      out.wheel_torque[wheel] =
          plain_range(in.wheel_torque[wheel], kMaxWheelTorque, InputFault::kWheelTorque);
    }
    // Cornering kinematics a_y = r v_x + dv_y/dt: away from transients each predicts the other.
    const bool kinematic = long_velocity.valid && math::abs(speed) >= kKinematicMinSpeed<Scalar>;
    const Expectation<Scalar> yaw_expected =
        relative_expectation(kinematic ? in.lat_accel.value / speed : Scalar(0), kYawAgreementAbs<Scalar>,
                             kinematic && in.lat_accel.valid);
    const Expectation<Scalar> lat_accel_expected = relative_expectation(
        in.yaw_rate.value * speed, kLatAccelAgreementAbs<Scalar>, kinematic && in.yaw_rate.valid);
    out.long_accel = guard(long_accel_, in.long_accel, limits_.max_abs_accel, limits_.max_accel_step, moving,
                           InputFault::kLongAccel);
    out.lat_accel = guard(lat_accel_, in.lat_accel, limits_.max_abs_accel, limits_.max_accel_step, moving,
                          InputFault::kLatAccel, lat_accel_expected);
    out.yaw_rate = guard(yaw_rate_, in.yaw_rate, limits_.max_abs_yaw_rate, limits_.max_yaw_rate_step, moving,
                         InputFault::kYawRate, yaw_expected);
    // A steering wheel held still is normal on a straight road, so steering has no frozen check.
    out.steering_wheel_angle = guard(steering_, in.steering_wheel_angle, limits_.max_abs_steer,
                                     limits_.max_abs_steer, false, InputFault::kSteering);
    // INS_Vy is noisy but never constant to the bit for long; it has no frozen check either, because a
    // straight road holds it at 0 within its resolution.
    const Expectation<Scalar> ins_expected{
        lat_velocity.value, math::max(kInsAgreementAbs<Scalar>, kInsAgreementRel<Scalar> * math::abs(speed)),
        lat_velocity.valid};
    out.ins_lat_velocity =
        guard(ins_lat_velocity_, in.ins_lat_velocity, limits_.max_wheel_speed, kMaxInsLatVelocityStep<Scalar>,
              false, InputFault::kInsVelocity, ins_expected);
    if (!math::is_finite(in.dt) || !(in.dt > Scalar(0))) {
      faults_ |= static_cast<std::uint16_t>(InputFault::kTimeStep);
    } else {
      faults_ |= straight_road_checks_.check(out, speed, kinematic, in.dt);
    }
    return out;
  }

  std::uint16_t faults() const { return faults_; }

 private:
  // PT_WheelTorques carries +-4094 Nm; anything beyond is a decoding or conditioning defect.
  static constexpr Scalar kMaxWheelTorque = Scalar(5000);
  // Below this |v_x| [m/s] a_y / v_x is noise: r and a_y do not predict each other.
  template <typename S>
  static constexpr S kKinematicMinSpeed = static_cast<S>(5.0L);
  // Agreement bands of a signal that jumped with what the car's motion says it should read: the larger
  // of an absolute floor and kRelativeAgreement of the expected value. Cornering transients and slides
  // (dv_y/dt) part r from a_y / v_x by up to about a third; the floors cover noise and a straight road.
  template <typename S>
  static constexpr S kRelativeAgreement = static_cast<S>(0.3L);
  template <typename S>
  static constexpr S kYawAgreementAbs = static_cast<S>(0.1L);  // [rad/s]
  template <typename S>
  static constexpr S kLatAccelAgreementAbs = static_cast<S>(1.0L);  // [m/s^2]
  // INS_Vy against the previous v_y (the model's while the INS is not trusted): the single-track
  // model's error grows with speed and utilisation (0.15 m/s rms in the half circle, up to 0.8 m/s
  // braking in a turn).
  template <typename S>
  static constexpr S kInsAgreementAbs = static_cast<S>(0.5L);  // [m/s]
  template <typename S>
  static constexpr S kInsAgreementRel = static_cast<S>(0.05L);  // [-] of |v_x|
  // Largest change of INS_Vy per sample [m/s]: |dv_y/dt| = |a_y - r v_x| stays below 2 g even in a
  // spin, 0.2 m/s in 10 ms, plus the INS noise (0.01-0.02 m/s).
  template <typename S>
  static constexpr S kMaxInsLatVelocityStep = static_cast<S>(0.5L);

  static Expectation<Scalar> relative_expectation(Scalar value, Scalar floor, bool valid) {
    return {value, math::max(floor, kRelativeAgreement<Scalar> * math::abs(value)), valid};
  }

  static InputFault wheel_bit(std::size_t wheel) {
    return static_cast<InputFault>(static_cast<std::uint16_t>(InputFault::kWheelSpeedFL) << wheel);
  }

  Measured<Scalar> guard(SignalGuard<Scalar>& memory, const Measured<Scalar>& input, Scalar max_abs,
                         Scalar max_step, bool check_frozen, InputFault bit,
                         const Expectation<Scalar>& expected = {}) {
    const Measured<Scalar> output =
        memory.check(input, max_abs, max_step, limits_.frozen_steps, check_frozen, expected);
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
  SignalGuard<Scalar> ins_lat_velocity_{};
  StraightRoadCrossChecks<Scalar> straight_road_checks_{};
  std::uint16_t faults_ = 0u;
};

}  // namespace mu::est
