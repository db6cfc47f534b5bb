#pragma once
// Per-wheel kinematics (docs/method.md section 5): wheel-centre velocities, their rotation into the wheel
// frame, slip angle, and slip ratio in the two conventions the method needs: the Magic Formula kappa
// (4.6) and Kiencke's s_L, s_S (1.2, (18)-(19)). Near standstill every slip divides by ~0, so a
// low-speed mode with hysteresis reports zero slips flagged invalid instead (docs/background.md 8.2 and
// 8.5: MPCC and gazebo had to patch exactly this singularity).
//
// Sign conventions follow types.hpp. All slips carry the sign of the force they produce, also in
// reverse: kappa > 0 pushes the car forward, alpha > 0 pushes it to the left.

#include <cstddef>

#include "estimator/road_model.hpp"  // KienckeSlip
#include "estimator/scalar_math.hpp"
#include "estimator/types.hpp"
#include "estimator/vehicle_model.hpp"

namespace mu::est {

// A conditioned input: valid == false means the caller found it missing (timeout, SNA, quality), and
// the value must not be read.
template <typename Scalar>
struct Measured {
  Scalar value = Scalar(0);
  bool valid = false;
};

template <typename Scalar>
struct BodyMotion {
  Scalar long_velocity = Scalar(0);  // v_x of the CG [m/s]
  Scalar lat_velocity = Scalar(0);   // v_y of the CG [m/s]
  Scalar yaw_rate = Scalar(0);       // r [rad/s]
};

// v_wheel = v_cg + r x p_wheel.
template <typename Scalar>
PlaneVector<Scalar> wheel_centre_velocity(const VehicleParams<Scalar>& params,
                                          const BodyMotion<Scalar>& motion, std::size_t wheel) {
  const PlaneVector<Scalar> position = wheel_position(params, wheel);
  PlaneVector<Scalar> velocity;
  velocity.x = motion.long_velocity - motion.yaw_rate * position.y;
  velocity.y = motion.lat_velocity + motion.yaw_rate * position.x;
  return velocity;
}

// The rotation from body axes into a wheel's frame: x along the wheel heading (v_cx), y to the wheel's
// left (v_cy). Its cosine and sine are evaluated once for everything a step rotates by that angle.
template <typename Scalar>
struct SteerRotation {
  explicit SteerRotation(Scalar steer_angle)
      : cos_steer(math::cos(steer_angle)), sin_steer(math::sin(steer_angle)) {}

  PlaneVector<Scalar> body_to_wheel(PlaneVector<Scalar> body) const {
    PlaneVector<Scalar> wheel_frame;
    wheel_frame.x = body.x * cos_steer + body.y * sin_steer;
    wheel_frame.y = -body.x * sin_steer + body.y * cos_steer;
    return wheel_frame;
  }

  Scalar cos_steer;
  Scalar sin_steer;
};

template <typename Scalar>
PlaneVector<Scalar> rotate_body_to_wheel(PlaneVector<Scalar> body, Scalar steer_angle) {
  return SteerRotation<Scalar>(steer_angle).body_to_wheel(body);
}

// alpha = -atan(v_cy / |v_cx|): forward this is delta - atan(v_Y / v_X) of docs/method.md section 5; with
// |v_cx| the lateral force keeps opposing lateral sliding in reverse. atan2 stays bounded at v_cx = 0.
template <typename Scalar>
Scalar slip_angle(PlaneVector<Scalar> wheel_velocity) {
  return -math::atan2(wheel_velocity.y, math::abs(wheel_velocity.x));
}

// MF kappa = (omega R - v_cx) / max(|v_cx|, v_min) (docs/method.md 4.6 and section 5).
template <typename Scalar>
Scalar slip_ratio(Scalar circumferential_speed, Scalar wheel_long_velocity, Scalar speed_floor) {
  return (circumferential_speed - wheel_long_velocity) /
         math::max(math::abs(wheel_long_velocity), speed_floor);
}

// Kiencke (18)-(19). The branch compares the tread speed with the wheel-centre speed along the
// heading, both measured in the direction of travel (u = |v_cx|, w = omega R sign(v_cx)):
//   braking (w <= u): s_L = (u - w) / u,  s_S = v_w sin(alpha) / v_w
//   driving (w >  u): s_L = (w - u) / w,  s_S = v_w sin(alpha) / w
// with v_w sin(alpha) = -v_cy. Here s_L is in [-1, 1] with the sign of kappa. It is clamped to [-1, 1], the
// domain of the Burckhardt curve: a wheel turning against the travel direction would otherwise exceed it.
template <typename Scalar>
KienckeSlip<Scalar> kiencke_slip(Scalar circumferential_speed, PlaneVector<Scalar> wheel_velocity,
                                 Scalar speed_floor) {
  const Scalar travel_sign = math::sign(wheel_velocity.x);
  const Scalar centre_speed = math::abs(wheel_velocity.x);
  const Scalar tread_speed = circumferential_speed * travel_sign;
  const Scalar lateral_slip_velocity = -wheel_velocity.y;
  const bool braking = tread_speed <= centre_speed;
  const Scalar long_denominator = math::max(braking ? centre_speed : tread_speed, speed_floor);
  const Scalar travel_speed =
      math::sqrt(wheel_velocity.x * wheel_velocity.x + wheel_velocity.y * wheel_velocity.y);
  const Scalar lat_denominator = math::max(braking ? travel_speed : tread_speed, speed_floor);
  KienckeSlip<Scalar> slip;
  slip.longitudinal =
      math::clamp(travel_sign * (tread_speed - centre_speed) / long_denominator, Scalar(-1), Scalar(1));
  slip.lateral = lateral_slip_velocity / lat_denominator;
  return slip;
}

// The v_x at which this wheel would roll freely with the given circumferential speed: the inverse of
// wheel_centre_velocity plus rotate_body_to_wheel for the v_cx component. Lets the reference speed
// compare wheels on the inner and outer side of a turn. The caller keeps |steer| well below 90 deg.
template <typename Scalar>
Scalar free_rolling_long_velocity(const VehicleParams<Scalar>& params, std::size_t wheel,
                                  Scalar circumferential_speed, Scalar lat_velocity, Scalar yaw_rate,
                                  Scalar front_steer_angle) {
  const PlaneVector<Scalar> position = wheel_position(params, wheel);
  const Scalar steer = wheel_steer_angle(front_steer_angle, wheel);
  const Scalar lateral_part = (lat_velocity + yaw_rate * position.x) * math::sin(steer);
  return (circumferential_speed - lateral_part) / math::cos(steer) + yaw_rate * position.y;
}

// How far from v_x a plausible wheel may read [m/s]: the free-rolling spread of a turn (yaw rate times
// half the track, the steer angle's cosine) when compared raw, slip below the peak of a braking or
// driven wheel, and the reference's own error. A wider band only delays the return of a wheel that
// jumped to a wrong level (input_guard.hpp) or the restart of v_x (motion_estimator.hpp).
template <typename Scalar>
Scalar wheel_agreement_band(Scalar long_velocity) {
  return math::max(math::lit<Scalar>(1.0L), math::lit<Scalar>(0.25L) * math::abs(long_velocity));
}

// Hysteresis on |v_x|: entered below low_speed_enter_below, left above low_speed_exit_above. It starts
// active, because a car whose speed is not yet known must not report slips. A non-finite speed counts
// as low speed.
template <typename Scalar>
class LowSpeedMode {
 public:
  bool update(const VehicleParams<Scalar>& params, Scalar long_velocity) {
    const Scalar speed = math::abs(long_velocity);
    if (!math::is_finite(speed) || speed < params.low_speed_enter_below) {
      active_ = true;
    } else if (speed > params.low_speed_exit_above) {
      active_ = false;
    }
    return active_;
  }
  bool active() const { return active_; }

 private:
  bool active_ = true;
};

// First-order sensitivity of a wheel's slips to errors of the body velocities v_x, v_y used to compute
// them [1/(m/s), rad/(m/s)]: the chain rule through the wheel-frame velocity (v_cx, v_cy), which moves
// by (cos delta, -sin delta) per unit v_x and (sin delta, cos delta) per unit v_y. With
// kappa = (w - u) / |u| and alpha = -atan2(v_cy, |u|) (u = v_cx):
//   dkappa/du = -sign(u) w / u^2,  dalpha/du = sign(u) v_cy / (u^2 + v_cy^2),  dalpha/dv_cy = -|u| / (u^2 +
//   v_cy^2).
template <typename Scalar>
struct SlipSensitivity {
  Scalar kappa_per_long_velocity = Scalar(0);
  Scalar kappa_per_lat_velocity = Scalar(0);
  Scalar alpha_per_long_velocity = Scalar(0);
  Scalar alpha_per_lat_velocity = Scalar(0);
};

template <typename Scalar>
SlipSensitivity<Scalar> slip_sensitivity(Scalar circumferential_speed, PlaneVector<Scalar> wheel_velocity,
                                         const SteerRotation<Scalar>& rotation, Scalar speed_floor) {
  const Scalar u = wheel_velocity.x;
  const Scalar speed_squared = u * u + wheel_velocity.y * wheel_velocity.y;
  SlipSensitivity<Scalar> s;
  if (!(math::abs(u) > speed_floor) || !(speed_squared > Scalar(0))) {
    return s;  // below the floor the slip denominators are constant: treated as insensitive
  }
  const Scalar kappa_per_u = -math::sign(u) * circumferential_speed / (u * u);
  const Scalar alpha_per_u = math::sign(u) * wheel_velocity.y / speed_squared;
  const Scalar alpha_per_v = -math::abs(u) / speed_squared;
  const Scalar c = rotation.cos_steer;
  const Scalar sn = rotation.sin_steer;
  s.kappa_per_long_velocity = kappa_per_u * c;
  s.kappa_per_lat_velocity = kappa_per_u * sn;
  s.alpha_per_long_velocity = alpha_per_u * c - alpha_per_v * sn;
  s.alpha_per_lat_velocity = alpha_per_u * sn + alpha_per_v * c;
  return s;
}

template <typename Scalar>
struct WheelSlips {
  PerWheel<PlaneVector<Scalar>> wheel_velocity{};   // (v_cx, v_cy) in each wheel frame [m/s]
  PerWheel<Scalar> slip_angle{};                    // alpha [rad]
  PerWheel<Scalar> slip_ratio{};                    // MF kappa [-]
  PerWheel<Scalar> kiencke_long{};                  // s_L [-]
  PerWheel<Scalar> kiencke_lat{};                   // s_S [-]
  PerWheel<SlipSensitivity<Scalar>> sensitivity{};  // to errors of v_x, v_y (valid with slip_ratio_valid)
  PerWheel<bool> slip_angle_valid{};
  PerWheel<bool> slip_ratio_valid{};  // also needs a valid wheel speed
  bool low_speed = true;
};

template <typename Scalar>
bool body_motion_finite(const BodyMotion<Scalar>& motion, Scalar front_steer_angle) {
  return math::is_finite(motion.long_velocity) && math::is_finite(motion.lat_velocity) &&
         math::is_finite(motion.yaw_rate) && math::is_finite(front_steer_angle);
}

// Slips of every wheel. A wheel whose own |v_cx| is below the slip speed floor (the inner rear wheel
// in a very tight turn) is treated like the low-speed mode: zero slip, invalid. Invalid slips are
// always exactly zero, so a consumer that ignores the flag still reads no slip rather than garbage.
template <typename Scalar>
WheelSlips<Scalar> compute_wheel_slips(const VehicleParams<Scalar>& params, const BodyMotion<Scalar>& motion,
                                       Scalar front_steer_angle,
                                       const PerWheel<Measured<Scalar>>& circumferential_speed,
                                       bool low_speed) {
  WheelSlips<Scalar> slips;
  slips.low_speed = low_speed;
  if (!body_motion_finite(motion, front_steer_angle)) {
    return slips;
  }
  for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
    const SteerRotation<Scalar> rotation(wheel_steer_angle(front_steer_angle, wheel));
    const PlaneVector<Scalar> velocity = rotation.body_to_wheel(wheel_centre_velocity(params, motion, wheel));
    slips.wheel_velocity[wheel] = velocity;
    const bool rolling = !low_speed && math::abs(velocity.x) >= params.slip_speed_floor;
    if (!rolling) {
      continue;
    }
    slips.slip_angle[wheel] = slip_angle(velocity);
    slips.slip_angle_valid[wheel] = true;
    const Measured<Scalar>& speed = circumferential_speed[wheel];
    if (!speed.valid || !math::is_finite(speed.value)) {
      continue;
    }
    slips.slip_ratio[wheel] = slip_ratio(speed.value, velocity.x, params.slip_speed_floor);
    slips.sensitivity[wheel] = slip_sensitivity(speed.value, velocity, rotation, params.slip_speed_floor);
    const KienckeSlip<Scalar> kiencke = kiencke_slip(speed.value, velocity, params.slip_speed_floor);
    slips.kiencke_long[wheel] = kiencke.longitudinal;
    slips.kiencke_lat[wheel] = kiencke.lateral;
    slips.slip_ratio_valid[wheel] = true;
  }
  return slips;
}

// The per-cycle entry point: updates the low-speed hysteresis from v_x, then computes the slips.
template <typename Scalar>
class WheelKinematics {
 public:
  explicit WheelKinematics(const VehicleParams<Scalar>& params) : params_(params) {}

  WheelSlips<Scalar> update(const BodyMotion<Scalar>& motion, Scalar front_steer_angle,
                            const PerWheel<Measured<Scalar>>& circumferential_speed) {
    const bool low_speed = low_speed_mode_.update(params_, motion.long_velocity);
    return compute_wheel_slips(params_, motion, front_steer_angle, circumferential_speed, low_speed);
  }

  bool low_speed() const { return low_speed_mode_.active(); }

 private:
  VehicleParams<Scalar> params_;
  LowSpeedMode<Scalar> low_speed_mode_;
};

}  // namespace mu::est
